/* A downstream C program built against the installed houle package: creates a small
 * scene from text, advances it, reads a probe, and checks the version. */
#include <houle.h>

#include <stdio.h>
#include <string.h>

static const char *scene =
    "dim = 2\n"
    "end_time = 0.1\n"
    "[fluid]\n"
    "gravity = [0.0, -9.81]\n"
    "reference_depth = 0.2\n"
    "[numerics]\n"
    "dx = 0.02\n"
    "[tank]\n"
    "min = [0.0, 0.0]\n"
    "max = [1.0, 0.5]\n"
    "walls = [\"left\", \"right\", \"bottom\"]\n"
    "[[fluid_box]]\n"
    "min = [0.0, 0.0]\n"
    "max = [0.2, 0.2]\n"
    "[[probe]]\n"
    "name = \"front\"\n"
    "kind = \"front\"\n";

int main(void)
{
    houle_sim *sim = NULL;
    double front = 0.0, t = 0.0;
    int64_t n = 0;
    houle_status s;

    if (strcmp(houle_version(), HOULE_VERSION_STRING) != 0) {
        fprintf(stderr, "library %s, header %s\n", houle_version(), HOULE_VERSION_STRING);
        return 1;
    }
    s = houle_create_from_toml(scene, &sim);
    if (s == HOULE_OK) {
        s = houle_advance(sim, 0.05);
    }
    if (s == HOULE_OK) {
        s = houle_time(sim, &t);
    }
    if (s == HOULE_OK) {
        s = houle_particle_count(sim, &n);
    }
    if (s == HOULE_OK) {
        s = houle_probe(sim, "front", &front);
    }
    if (s != HOULE_OK) {
        fprintf(stderr, "consumer: %s: %s\n", houle_status_name(s), houle_last_error_message());
        houle_destroy(sim);
        return 1;
    }
    printf("consumer: houle %s, %ld particles, t = %g s, front = %.4f m\n", houle_version(),
           (long)n, t, front);
    houle_destroy(sim);
    return (t == 0.05 && front > 0.2) ? 0 : 1;
}
