/*
 * dam_break: a C host that owns the time loop.
 *
 *   dam_break SCENE.toml OUT.csv [INTERVAL [END_TIME]]
 *
 * Creates a simulation from SCENE.toml, then every INTERVAL seconds of physical time
 * (default 0.01 s) until END_TIME (default: the scene's end_time) advances the solver to
 * that time, reads the wall pressure (probe "p1", Pa) and the surge front (probe "front",
 * m), prints them and appends them to OUT.csv (header `time,p1,front`). The sampling
 * times are k * INTERVAL, as in the runner `houle run`, so with the same interval both
 * give the same numbers.
 */
#include "houle.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Prints the failure of `what` with houle's message; returns 1 on failure, 0 on success. */
static int failed(houle_status s, const char *what)
{
    if (s == HOULE_OK) {
        return 0;
    }
    fprintf(stderr, "dam_break: %s: %s: %s\n", what, houle_status_name(s),
            houle_last_error_message());
    return 1;
}

/* Parses a positive, finite number; returns 0 on success. */
static int parse_positive(const char *text, double *out)
{
    char *end = NULL;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !(v > 0.0) || !isfinite(v)) {
        return 1;
    }
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    const char *scene_path;
    const char *csv_path;
    double interval = 0.01;
    double end_time = -1.0;
    houle_sim *sim = NULL;
    int32_t i_p1 = -1, i_front = -1;
    FILE *csv = NULL;
    long k;
    int rc = 0;

    if (argc < 3 || argc > 5) {
        fprintf(stderr, "usage: %s SCENE.toml OUT.csv [INTERVAL [END_TIME]]\n", argv[0]);
        return 2;
    }
    scene_path = argv[1];
    csv_path = argv[2];
    if (argc >= 4 && parse_positive(argv[3], &interval)) {
        fprintf(stderr, "dam_break: INTERVAL = %s: not a positive number\n", argv[3]);
        return 2;
    }
    if (argc >= 5 && parse_positive(argv[4], &end_time)) {
        fprintf(stderr, "dam_break: END_TIME = %s: not a positive number\n", argv[4]);
        return 2;
    }

    if (failed(houle_create(scene_path, &sim), "houle_create")) {
        return 1;
    }
    if (end_time < 0.0 && failed(houle_end_time(sim, &end_time), "houle_end_time")) {
        rc = 1;
        goto done;
    }
    /* Look the probes up once; read them by index in the loop. */
    if (failed(houle_probe_index(sim, "p1", &i_p1), "houle_probe_index(p1)") ||
        failed(houle_probe_index(sim, "front", &i_front), "houle_probe_index(front)")) {
        rc = 1;
        goto done;
    }
    csv = fopen(csv_path, "w");
    if (csv == NULL) {
        perror(csv_path);
        rc = 1;
        goto done;
    }
    fprintf(csv, "time,p1,front\n");
    printf("%10s %14s %10s\n", "t (s)", "p1 (Pa)", "front (m)");

    for (k = 0;; ++k) {
        double target = (double)k * interval;
        double t, p1, front;
        if (target > end_time * (1.0 + 1e-12)) {
            break;
        }
        if (failed(houle_advance(sim, target), "houle_advance") ||
            failed(houle_time(sim, &t), "houle_time") ||
            failed(houle_probe_by_index(sim, i_p1, &p1), "houle_probe_by_index(p1)") ||
            failed(houle_probe_by_index(sim, i_front, &front), "houle_probe_by_index(front)")) {
            rc = 1;
            break;
        }
        printf("%10.4f %14.3f %10.5f\n", t, p1, front);
        /* %.17g: the CSV round-trips every double exactly */
        fprintf(csv, "%.17g,%.17g,%.17g\n", t, p1, front);
    }

    if (fclose(csv) != 0) {
        perror(csv_path);
        rc = 1;
    }
    if (rc == 0) {
        int64_t steps = 0;
        if (!failed(houle_step_count(sim, &steps), "houle_step_count")) {
            fprintf(stderr, "dam_break: %ld steps to t = %g s; wrote %s\n", (long)steps,
                    end_time, csv_path);
        }
    }
done:
    houle_destroy(sim);
    return rc;
}
