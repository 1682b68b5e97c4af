/*
 * bench_step: the cost of crossing the C boundary. Steps a scene a fixed number of times
 * through houle_step and prints the wall time; examples/bench_step.rs does the same
 * through the Rust API (docs/BENCHMARKS_C.md compares the two). Then times a call that does
 * almost nothing (houle_time), which is the cost of the crossing itself.
 *
 *   bench_step SCENE.toml [STEPS]        (default 2000 steps)
 */
#define _POSIX_C_SOURCE 199309L
#include "houle.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define CALLS 10000000

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    houle_sim *sim = NULL;
    long steps = 2000, k;
    double t0, t1, dt = 0.0, t = 0.0;
    int64_t n = 0;
    houle_status s;

    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: %s SCENE.toml [STEPS]\n", argv[0]);
        return 2;
    }
    if (argc == 3) {
        steps = strtol(argv[2], NULL, 10);
        if (steps <= 0) {
            fprintf(stderr, "bench_step: STEPS = %s: not a positive integer\n", argv[2]);
            return 2;
        }
    }
    s = houle_create(argv[1], &sim);
    if (s != HOULE_OK) {
        fprintf(stderr, "bench_step: %s\n", houle_last_error_message());
        return 1;
    }
    houle_particle_count(sim, &n);
    t0 = now();
    for (k = 0; k < steps && s == HOULE_OK; ++k) {
        s = houle_step(sim, &dt);
    }
    t1 = now();
    if (s != HOULE_OK) {
        fprintf(stderr, "bench_step: step %ld: %s\n", k, houle_last_error_message());
        houle_destroy(sim);
        return 1;
    }
    houle_time(sim, &t);
    printf("c: %ld particles, %ld steps to t = %.6f s: %.3f s wall, %.1f us/step\n", (long)n,
           steps, t, t1 - t0, 1e6 * (t1 - t0) / (double)steps);

    /* The crossing alone: a call that does almost nothing (checks, panic boundary). */
    t0 = now();
    for (k = 0; k < CALLS; ++k) {
        s |= houle_time(sim, &t);
    }
    t1 = now();
    printf("c: houle_time: %.1f ns/call (%d calls)\n", 1e9 * (t1 - t0) / CALLS, CALLS);
    if (s != HOULE_OK) {
        houle_destroy(sim);
        return 1;
    }
    houle_destroy(sim);
    return 0;
}
