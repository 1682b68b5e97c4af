/*
 * test_guardrails: each accuracy guardrail (docs/SCENE.md, "Limits") seen from C.
 *
 *   test_guardrails SCENE...
 *
 * Each scene's first line is "# guardrail: TEXT". The scene is created, stepped three times,
 * and one of houle_warning_message's warnings must contain TEXT. Then the same scene with
 * `strict = true` put under [numerics] must fail with a message containing TEXT: at
 * creation (HOULE_ERR_SCENE) for a guardrail of the scene, or at a step (HOULE_ERR_UNSTABLE)
 * for one measured while stepping. Then the guardrail on host positions: a still tank's
 * lattice moved dx/2 down by houle_set_positions (its first row on the bed) warns, and with
 * `strict = true` is refused, the positions unchanged.
 */
#include "expect.h"
#include "houle.h"
#include "read_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TAG "# guardrail: "

/* Whether a warning of `sim` contains `needle` (and prints the one that does). */
static int has_warning(const houle_sim *sim, const char *needle)
{
    char message[2048];
    int32_t n = -1, i;
    EXPECT(houle_warning_count(sim, &n), HOULE_OK, NULL);
    for (i = 0; i < n; ++i) {
        EXPECT(houle_warning_message(sim, i, message, sizeof message), HOULE_OK, NULL);
        if (strstr(message, needle) != NULL) {
            printf("     warning: %s\n", message);
            return 1;
        }
    }
    return 0;
}

/* The scene with `strict = true` as the first key of [numerics]; NULL without one. */
static char *strict_scene(const char *text)
{
    const char *at = strstr(text, "[numerics]\n");
    const char *key = "strict = true\n";
    size_t head, len = strlen(text) + strlen(key) + 1;
    char *out;
    if (at == NULL || (out = (char *)malloc(len)) == NULL) {
        return NULL;
    }
    head = (size_t)(at - text) + strlen("[numerics]\n");
    memcpy(out, text, head);
    strcpy(out + head, key);
    strcat(out, text + head);
    return out;
}

static void check_scene(const char *path)
{
    char needle[512];
    char *text = read_file(path), *strict;
    const char *end;
    houle_sim *sim = NULL;
    double dt = 0.0;
    int k, failed = 0;
    houle_status s = HOULE_OK;
    printf("%s\n", path);
    TRUE(text != NULL && strncmp(text, TAG, strlen(TAG)) == 0);
    if (text == NULL || strncmp(text, TAG, strlen(TAG)) != 0) {
        free(text);
        return;
    }
    end = strchr(text, '\n');
    snprintf(needle, sizeof needle, "%.*s", (int)(end - text - (long)strlen(TAG)),
             text + strlen(TAG));

    EXPECT(houle_create(path, &sim), HOULE_OK, NULL);
    if (sim == NULL) {
        free(text);
        return;
    }
    for (k = 0; k < 3; ++k) {
        EXPECT(houle_step(sim, &dt), HOULE_OK, NULL);
    }
    TRUE(has_warning(sim, needle));
    houle_destroy(sim);
    sim = NULL;

    strict = strict_scene(text);
    TRUE(strict != NULL);
    if (strict != NULL) {
        s = houle_create_from_toml(strict, &sim);
        if (s == HOULE_OK) {
            for (k = 0; k < 3 && !failed; ++k) {
                s = houle_step(sim, &dt);
                failed = s != HOULE_OK;
            }
            EXPECT(s, HOULE_ERR_UNSTABLE, needle);
            TRUE(strstr(houle_last_error_message(), "numerics.strict = true") != NULL);
            houle_destroy(sim);
        } else {
            EXPECT(s, HOULE_ERR_SCENE, needle);
            TRUE(strstr(houle_last_error_message(), "numerics.strict = true") != NULL);
        }
        free(strict);
    }
    free(text);
}

static const char *TANK = "dim = 2\n"
                          "end_time = 1.0\n"
                          "[fluid]\n"
                          "gravity = [0.0, -9.81]\n"
                          "reference_depth = 0.2\n"
                          "[numerics]\n"
                          "dx = 0.02\n"
                          "[tank]\n"
                          "min = [0.0, 0.0]\n"
                          "max = [0.4, 0.4]\n"
                          "walls = [\"left\", \"right\", \"bottom\"]\n"
                          "[[fluid_box]]\n"
                          "min = [0.0, 0.0]\n"
                          "max = [0.4, 0.2]\n";

/* Each particle moved dx/2 down: the first row on the bed. */
static void check_host_positions(void)
{
    houle_sim *sim = NULL;
    int64_t n = 0, i;
    double *x, *back, dt = 0.0;
    char *strict = strict_scene(TANK);
    printf("host positions on the bed\n");
    EXPECT(houle_create_from_toml(TANK, &sim), HOULE_OK, NULL);
    EXPECT(houle_particle_count(sim, &n), HOULE_OK, NULL);
    x = (double *)malloc(sizeof(double) * (size_t)(2 * n));
    back = (double *)malloc(sizeof(double) * (size_t)(2 * n));
    if (x == NULL || back == NULL || strict == NULL) {
        TRUE(0);
        return;
    }
    EXPECT(houle_get_positions(sim, x, 2 * n), HOULE_OK, NULL);
    for (i = 0; i < n; ++i) {
        x[2 * i + 1] -= 0.01;
    }
    EXPECT(houle_get_positions(sim, back, 2 * n), HOULE_OK, NULL);
    EXPECT(houle_set_positions(sim, x, 2 * n), HOULE_OK, NULL);
    TRUE(has_warning(sim, "20 particle(s) within dx/4"));
    EXPECT(houle_step(sim, &dt), HOULE_OK, NULL);
    TRUE(dt > 0.0);
    houle_destroy(sim);
    EXPECT(houle_create_from_toml(strict, &sim), HOULE_OK, NULL);
    EXPECT(houle_set_positions(sim, x, 2 * n), HOULE_ERR_INVALID_ARGUMENT, "within dx/4");
    TRUE(strstr(houle_last_error_message(), "numerics.strict = true") != NULL);
    EXPECT(houle_get_positions(sim, x, 2 * n), HOULE_OK, NULL);
    TRUE(memcmp(x, back, sizeof(double) * (size_t)(2 * n)) == 0); /* unchanged */
    houle_destroy(sim);
    free(strict);
    free(x);
    free(back);
}

int main(int argc, char **argv)
{
    int i;
    if (argc < 2) {
        fprintf(stderr, "usage: test_guardrails SCENE...\n");
        return 2;
    }
    for (i = 1; i < argc; ++i) {
        check_scene(argv[i]);
    }
    check_host_positions();
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
