/*
 * wave_channel_host: a C host that drives the wavemaker from its own time loop.
 *
 *   wave_channel_host SCENE.toml OUT.csv INTERVAL END_TIME AMPLITUDE FREQUENCY [RAMP]
 *
 * SCENE.toml has [wavemaker] motion = "host". Before every step the host computes the
 * paddle of `motion = "regular"` (order 1) at the current time t and gives it with
 * houle_set_wavemaker:
 *
 *   X(t) = r(t) a sin(w t),   U(t) = r'(t) a sin(w t) + r(t) a w cos(w t),
 *   r(t) = (1 - cos(pi t / T)) / 2 for t < T, 1 after; r'(t) = (pi / (2 T)) sin(pi t / T),
 *
 * with a = AMPLITUDE (m), w = 2 pi FREQUENCY and T = RAMP (s; default two periods, as the
 * scene's default). Through each step the piston moves at U; a host coupling a wave
 * model would give its own X and U here. Every INTERVAL seconds the probe values are
 * written to OUT.csv (header `time,<probe names>`), at the times k * INTERVAL the runner
 * `houle run` samples, so the output compares with the regular run's probes.csv.
 */
#include "houle.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define MAX_PROBES 64

static int failed(houle_status s, const char *what)
{
    if (s == HOULE_OK) {
        return 0;
    }
    fprintf(stderr, "wave_channel_host: %s: %s: %s\n", what, houle_status_name(s),
            houle_last_error_message());
    return 1;
}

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

/* The regular paddle of order 1 with its ramp (docs/SCENE.md, "[wavemaker]"). */
static void paddle(double t, double a, double f, double ramp, double *x, double *u)
{
    const double pi = 3.14159265358979323846;
    double w = 2.0 * pi * f;
    double r = 1.0, dr = 0.0;
    if (ramp > 0.0 && t < ramp) {
        double c = pi / ramp;
        r = 0.5 * (1.0 - cos(c * t));
        dr = 0.5 * c * sin(c * t);
    }
    *x = r * (a * sin(w * t));
    *u = dr * (a * sin(w * t)) + r * (w * (a * cos(w * t)));
}

int main(int argc, char **argv)
{
    double interval, end_time, a, f, ramp;
    houle_sim *sim = NULL;
    int32_t n = 0, i;
    double values[MAX_PROBES];
    char name[256];
    FILE *csv = NULL;
    long k;
    int rc = 0;

    if (argc < 7 || argc > 8 || parse_positive(argv[3], &interval) ||
        parse_positive(argv[4], &end_time) || parse_positive(argv[5], &a) ||
        parse_positive(argv[6], &f)) {
        fprintf(stderr,
                "usage: %s SCENE.toml OUT.csv INTERVAL END_TIME AMPLITUDE FREQUENCY [RAMP]\n"
                "       (all numbers positive)\n",
                argv[0]);
        return 2;
    }
    ramp = 2.0 / f;
    if (argc == 8 && parse_positive(argv[7], &ramp)) {
        fprintf(stderr, "wave_channel_host: RAMP = %s: not a positive number\n", argv[7]);
        return 2;
    }
    if (failed(houle_create(argv[1], &sim), "houle_create")) {
        return 1;
    }
    if (failed(houle_probe_count(sim, &n), "houle_probe_count")) {
        rc = 1;
        goto done;
    }
    if (n > MAX_PROBES) {
        fprintf(stderr, "wave_channel_host: %d probe columns, at most %d\n", (int)n, MAX_PROBES);
        rc = 1;
        goto done;
    }
    csv = fopen(argv[2], "w");
    if (csv == NULL) {
        perror(argv[2]);
        rc = 1;
        goto done;
    }
    fprintf(csv, "time");
    for (i = 0; i < n; ++i) {
        if (failed(houle_probe_name(sim, i, name, (int64_t)sizeof name), "houle_probe_name")) {
            rc = 1;
            goto done;
        }
        fprintf(csv, ",%s", name);
    }
    fprintf(csv, "\n");

    for (k = 0; rc == 0; ++k) {
        double target = (double)k * interval;
        double t = 0.0;
        if (target > end_time * (1.0 + 1e-12)) {
            break;
        }
        if (failed(houle_time(sim, &t), "houle_time")) {
            rc = 1;
            break;
        }
        /* the host's own loop: set the paddle, take one step of at most what is left */
        /* as houle_advance: a remainder below 1e-12 of the target is no step */
        while (t < target && target - t > 1e-12 * fmax(fabs(target), 1.0)) {
            double x, u, dt;
            paddle(t, a, f, ramp, &x, &u);
            if (failed(houle_set_wavemaker(sim, x, u), "houle_set_wavemaker") ||
                failed(houle_step_limited(sim, target - t, &dt), "houle_step_limited") ||
                failed(houle_time(sim, &t), "houle_time")) {
                rc = 1;
                break;
            }
        }
        if (rc != 0 ||
            failed(houle_get_probe_values(sim, values, n), "houle_get_probe_values")) {
            rc = 1;
            break;
        }
        fprintf(csv, "%.17g", t);
        for (i = 0; i < n; ++i) {
            fprintf(csv, ",%.17g", values[i]);
        }
        fprintf(csv, "\n");
    }
    if (rc == 0) {
        double x = 0.0, u = 0.0;
        if (!failed(houle_get_wavemaker(sim, &x, &u), "houle_get_wavemaker")) {
            fprintf(stderr, "wave_channel_host: t = %g s, paddle at %.6e m moving at %.6e m/s\n",
                    end_time, x, u);
        }
    }
done:
    if (csv != NULL && fclose(csv) != 0) {
        perror(argv[2]);
        rc = 1;
    }
    houle_destroy(sim);
    return rc;
}
