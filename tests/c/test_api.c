/*
 * test_api: every function of houle.h on its success path.
 *
 *   test_api SCENE.toml
 *
 * SCENE.toml is scenes/dam_break.toml (5000 particles, probes p1, front, eta).
 */
#include "houle.h"
#include "read_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
static int checks = 0;

#define OK(call)                                                                            \
    do {                                                                                    \
        houle_status s_ = (call);                                                           \
        ++checks;                                                                           \
        if (s_ != HOULE_OK) {                                                               \
            fprintf(stderr, "FAIL line %d: %s: %s: %s\n", __LINE__, #call,                  \
                    houle_status_name(s_), houle_last_error_message());                     \
            ++failures;                                                                     \
        }                                                                                   \
    } while (0)
#define TRUE(cond)                                                                          \
    do {                                                                                    \
        ++checks;                                                                           \
        if (!(cond)) {                                                                      \
            fprintf(stderr, "FAIL line %d: %s\n", __LINE__, #cond);                         \
            ++failures;                                                                     \
        }                                                                                   \
    } while (0)

int main(int argc, char **argv)
{
    static const char *status_names[] = {
        "HOULE_OK",          "HOULE_ERR_NULL_ARGUMENT", "HOULE_ERR_INVALID_ARGUMENT",
        "HOULE_ERR_SCENE",   "HOULE_ERR_IO",            "HOULE_ERR_UNSTABLE",
        "HOULE_ERR_MPI",     "HOULE_ERR_PANIC",         "HOULE_ERR_BUFFER_TOO_SHORT",
        "HOULE_ERR_NOT_FOUND",
    };
    static const houle_status statuses[] = {
        HOULE_OK,           HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT,
        HOULE_ERR_SCENE,    HOULE_ERR_IO,            HOULE_ERR_UNSTABLE,
        HOULE_ERR_MPI,      HOULE_ERR_PANIC,         HOULE_ERR_BUFFER_TOO_SHORT,
        HOULE_ERR_NOT_FOUND,
    };
    char version[64];
    houle_sim *sim = NULL, *sim2 = NULL;
    char *text;
    int32_t dim = 0, np = 0, i_p1 = -1, i_front = -1, i_eta = -1, failed = -1;
    int64_t n = 0, steps = -1, i;
    int64_t in_column = 0, at_rest = 0, near_rho0 = 0, hydrostatic = 0;
    double t = -1, dt = -1, dt2 = -1, t_end = -1, p1, p1_i, front, front_i, *values;
    double *xy, *uv, *rho, *p, *w, x_lo = -7, x_hi = -7;
    int64_t rotating = 0, curl_exact = 0;
    int64_t *ids, distinct = 0;
    char *seen;
    char name[16];
    size_t k;

    if (argc != 2) {
        fprintf(stderr, "usage: %s SCENE.toml\n", argv[0]);
        return 2;
    }

    /* version: the library's, the header's macros, and the composite */
    TRUE(strcmp(houle_version(), HOULE_VERSION_STRING) == 0);
    snprintf(version, sizeof version, "%d.%d.%d", HOULE_VERSION_MAJOR, HOULE_VERSION_MINOR,
             HOULE_VERSION_PATCH);
    TRUE(strncmp(houle_version(), version, strlen(version)) == 0);
    TRUE(HOULE_VERSION_NUMBER ==
         HOULE_VERSION_MAJOR * 10000 + HOULE_VERSION_MINOR * 100 + HOULE_VERSION_PATCH);
#if HOULE_VERSION_NUMBER < 100
#error "HOULE_VERSION_NUMBER is not usable in #if"
#endif

    /* status values and names */
    for (k = 0; k < sizeof statuses / sizeof statuses[0]; ++k) {
        TRUE((size_t)statuses[k] == k);
        TRUE(strcmp(houle_status_name(statuses[k]), status_names[k]) == 0);
    }

    /* create from a file and from the same text */
    OK(houle_create(argv[1], &sim));
    text = read_file(argv[1]);
    TRUE(text != NULL);
    if (sim == NULL || text == NULL) {
        return 1;
    }
    OK(houle_create_from_toml(text, &sim2));
    free(text);

    OK(houle_dim(sim, &dim));
    TRUE(dim == 2);
    OK(houle_particle_count(sim, &n));
    TRUE(n == 5000);
    OK(houle_time(sim, &t));
    TRUE(t == 0.0);
    OK(houle_dt(sim, &dt));
    TRUE(dt == 0.0);
    OK(houle_end_time(sim, &t_end));
    TRUE(t_end == 2.0);
    OK(houle_step_count(sim, &steps));
    TRUE(steps == 0);
    OK(houle_has_failed(sim, &failed));
    TRUE(failed == 0);

    /* fields: positions inside the initial water column, fluid at rest, rho near rho0 */
    xy = (double *)malloc(sizeof(double) * (size_t)(2 * n));
    uv = (double *)malloc(sizeof(double) * (size_t)(2 * n));
    rho = (double *)malloc(sizeof(double) * (size_t)n);
    p = (double *)malloc(sizeof(double) * (size_t)n);
    if (!xy || !uv || !rho || !p) {
        return 1;
    }
    OK(houle_get_positions(sim, xy, 2 * n));
    OK(houle_get_velocities(sim, uv, 2 * n));
    OK(houle_set_velocities(sim, uv, 2 * n)); /* the same values: nothing changes */
    OK(houle_set_positions(sim, xy, 2 * n));  /* the same values: nothing changes */
    OK(houle_get_densities(sim, rho, n));
    OK(houle_get_pressures(sim, p, n));
    for (i = 0; i < n; ++i) {
        in_column += xy[2 * i] > 0.0 && xy[2 * i] < 1.2 && xy[2 * i + 1] > 0.0 &&
                     xy[2 * i + 1] < 0.6;
        at_rest += uv[2 * i] == 0.0 && uv[2 * i + 1] == 0.0;
        near_rho0 += fabs(rho[i] / 1000.0 - 1.0) < 0.01;
        hydrostatic += p[i] > -1.0 && p[i] < 1000.0 * 9.81 * 0.6 * 1.05;
    }
    TRUE(in_column == n);
    TRUE(at_rest == n);
    TRUE(near_rho0 == n);
    TRUE(hydrostatic == n);

    /* vorticity: a rigid rotation at 0.5 rad/s has omega = 1 1/s wherever the fluid fills
       the kernel's support away from the walls (the free surface included) */
    w = (double *)malloc(sizeof(double) * (size_t)n);
    if (!w) {
        return 1;
    }
    for (i = 0; i < n; ++i) {
        uv[2 * i] = -0.5 * (xy[2 * i + 1] - 0.3);
        uv[2 * i + 1] = 0.5 * (xy[2 * i] - 0.6);
    }
    OK(houle_set_velocities(sim, uv, 2 * n));
    OK(houle_get_vorticity(sim, w, n));
    for (i = 0; i < n; ++i) {
        if (xy[2 * i] > 0.06 && xy[2 * i + 1] > 0.06) {
            rotating += 1;
            curl_exact += fabs(w[i] - 1.0) < 1e-9;
        }
    }
    TRUE(rotating > n / 2);
    TRUE(curl_exact == rotating);
    for (i = 0; i < 2 * n; ++i) {
        uv[i] = 0.0;
    }
    OK(houle_set_velocities(sim, uv, 2 * n)); /* at rest again */
    free(w);

    /* global ids: a permutation of 0 .. n-1 */
    ids = (int64_t *)malloc(sizeof(int64_t) * (size_t)n);
    seen = (char *)calloc((size_t)n, 1);
    if (!ids || !seen) {
        return 1;
    }
    OK(houle_get_ids(sim, ids, n));
    for (i = 0; i < n; ++i) {
        if (ids[i] >= 0 && ids[i] < n && !seen[ids[i]]) {
            seen[ids[i]] = 1;
            ++distinct;
        }
    }
    TRUE(distinct == n);
    free(seen);
    free(ids);

    /* slabs: a serial simulation has one slab, the tank [0, 3.2196] along x; a slab that
     * covers the tank can be set (the bad ones are in test_errors.c) */
    OK(houle_get_slab(sim, &x_lo, &x_hi));
    TRUE(x_lo == 0.0 && x_hi == 3.2196);
    OK(houle_set_slab(sim, -1.0, 10.0));
    OK(houle_get_slab(sim, &x_lo, &x_hi));
    TRUE(x_lo == -1.0 && x_hi == 10.0);
    OK(houle_set_slab(sim, 0.0, 3.2196));
    OK(houle_get_slab(sim, &x_lo, &x_hi));
    TRUE(x_lo == 0.0 && x_hi == 3.2196);

    /* probes: by name, by index, all at once. The scene has p1 first, front and eta
     * among the others (scene order). */
    OK(houle_probe_count(sim, &np));
    TRUE(np >= 3);
    OK(houle_probe_index(sim, "p1", &i_p1));
    OK(houle_probe_index(sim, "front", &i_front));
    OK(houle_probe_index(sim, "eta", &i_eta));
    TRUE(i_p1 == 0 && i_front > i_p1 && i_eta > i_front && i_eta < np);
    OK(houle_probe_name(sim, i_front, name, (int64_t)sizeof name));
    TRUE(strcmp(name, "front") == 0);
    OK(houle_probe_name(sim, i_eta, name, 4)); /* exactly strlen + 1 */
    TRUE(strcmp(name, "eta") == 0);
    for (k = 0; k < (size_t)np; ++k) {
        int32_t back = -1;
        OK(houle_probe_name(sim, (int32_t)k, name, (int64_t)sizeof name));
        OK(houle_probe_index(sim, name, &back));
        TRUE(back == (int32_t)k);
    }
    values = (double *)malloc(sizeof(double) * (size_t)np);
    if (values == NULL) {
        return 1;
    }

    /* one step, one limited step, then advance to a time */
    OK(houle_step(sim, &dt));
    TRUE(dt > 1e-6 && dt < 1e-3);
    OK(houle_time(sim, &t));
    TRUE(t == dt);
    OK(houle_dt(sim, &dt2));
    TRUE(dt2 == dt);
    OK(houle_step_limited(sim, 1e-6, &dt2));
    TRUE(dt2 == 1e-6);
    OK(houle_advance(sim, 0.01));
    OK(houle_time(sim, &t));
    TRUE(t == 0.01);
    OK(houle_advance(sim, 0.01)); /* already there: nothing to do */
    OK(houle_step_count(sim, &steps));
    TRUE(steps > 10);

    OK(houle_probe(sim, "p1", &p1));
    OK(houle_probe_by_index(sim, i_p1, &p1_i));
    OK(houle_probe(sim, "front", &front));
    OK(houle_probe_by_index(sim, i_front, &front_i));
    OK(houle_get_probe_values(sim, values, np));
    TRUE(p1 == p1_i && p1 == values[i_p1]);
    TRUE(front == front_i && front == values[i_front]);
    TRUE(front > 1.19 && front < 1.3);
    TRUE(values[i_eta] > 0.55 && values[i_eta] < 0.65);

    /* the two handles are independent: the second one is still at t = 0 */
    OK(houle_time(sim2, &t));
    TRUE(t == 0.0);
    /* and the same scene from text steps like the one from the file */
    OK(houle_step(sim2, &dt2));
    TRUE(dt2 > 0.0);

    free(values);
    free(xy);
    free(uv);
    free(rho);
    free(p);
    houle_destroy(sim);
    houle_destroy(sim2);
    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
