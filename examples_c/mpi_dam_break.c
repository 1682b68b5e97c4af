/*
 * mpi_dam_break: an MPI host that owns the time loop.
 *
 *   mpirun -np N mpi_dam_break SCENE.toml OUT.csv [INTERVAL [END_TIME]]
 *
 * The MPI twin of dam_break.c (libhoule built with MPI: CMake -DHOULE_WITH_MPI=ON).
 * Initialises MPI with MPI_THREAD_FUNNELED (houle runs its own threads in each rank; only
 * this thread talks to MPI), creates the simulation decomposed over MPI_COMM_WORLD, then
 * every INTERVAL seconds of physical time (default 0.01 s) until END_TIME (default: the
 * scene's end_time) advances it to that time and reads the wall pressure (probe "p1", Pa)
 * and the surge front (probe "front", m). Every rank gets the same probe values; each rank
 * checks that its values are bitwise rank 0's, and the run fails on any difference.
 * Rank 0 prints them and writes OUT.csv in dam_break.c's format (header `time,p1,front`,
 * %.17g), so the file compares bit for bit with the serial runner's probes.csv. The
 * particles and the slab of each rank are printed at the start and at the end (the slabs
 * move as houle rebalances them).
 */
#include "houle.h"

#include <mpi.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int rank = 0;
static int size = 1;

/* Prints the failure of `what` with houle's message; returns 1 on failure, 0 on success. */
static int failed(houle_status s, const char *what)
{
    if (s == HOULE_OK) {
        return 0;
    }
    fprintf(stderr, "mpi_dam_break (rank %d): %s: %s: %s\n", rank, what, houle_status_name(s),
            houle_last_error_message());
    return 1;
}

/* 1 on every rank when `bad` is nonzero on some rank: the ranks stop together. */
static int any(int bad)
{
    int all = 0;
    MPI_Allreduce(&bad, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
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

/* Rank 0 prints every rank's particle count and slab (houle_get_slab). Returns 1 on
 * every rank when some rank failed. */
static int print_ranks(const houle_sim *sim, const char *when)
{
    int64_t n = -1;
    double slab[2] = {NAN, NAN};
    int64_t *counts = NULL;
    double *slabs = NULL;
    int bad = failed(houle_particle_count(sim, &n), "houle_particle_count");
    bad |= failed(houle_get_slab(sim, &slab[0], &slab[1]), "houle_get_slab");
    if (rank == 0) {
        counts = (int64_t *)malloc(sizeof(int64_t) * (size_t)size);
        slabs = (double *)malloc(sizeof(double) * 2 * (size_t)size);
        bad |= counts == NULL || slabs == NULL;
    }
    if (any(bad)) {
        free(counts);
        free(slabs);
        return 1;
    }
    MPI_Gather(&n, 1, MPI_INT64_T, counts, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
    MPI_Gather(slab, 2, MPI_DOUBLE, slabs, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        int64_t total = 0;
        int r;
        for (r = 0; r < size; ++r) {
            printf("%s: rank %d: %6ld particles, slab [%.6g, %.6g) m\n", when, r,
                   (long)counts[r], slabs[2 * r], slabs[2 * r + 1]);
            total += counts[r];
        }
        printf("%s: %ld particles on %d ranks\n", when, (long)total, size);
    }
    free(counts);
    free(slabs);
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
    long k, samples = 0;
    int provided = MPI_THREAD_SINGLE;
    int rc = 0;

    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (provided < MPI_THREAD_FUNNELED) {
        if (rank == 0) {
            fprintf(stderr, "mpi_dam_break: the MPI library gives thread level %d, below "
                            "MPI_THREAD_FUNNELED\n", provided);
        }
        MPI_Finalize();
        return 1;
    }

    if (argc < 3 || argc > 5) {
        if (rank == 0) {
            fprintf(stderr, "usage: mpirun -np N %s SCENE.toml OUT.csv [INTERVAL [END_TIME]]\n",
                    argv[0]);
        }
        MPI_Finalize();
        return 2;
    }
    scene_path = argv[1];
    csv_path = argv[2];
    if ((argc >= 4 && parse_positive(argv[3], &interval)) ||
        (argc >= 5 && parse_positive(argv[4], &end_time))) {
        if (rank == 0) {
            fprintf(stderr, "mpi_dam_break: INTERVAL and END_TIME must be positive numbers\n");
        }
        MPI_Finalize();
        return 2;
    }

    /* Collective: every rank reads the scene and gets its slab of the particles. The
     * communicator goes by its Fortran handle. */
    if (any(failed(houle_create_mpi(scene_path, MPI_Comm_c2f(MPI_COMM_WORLD), &sim),
                   "houle_create_mpi"))) {
        houle_destroy(sim); /* NULL where the create failed */
        MPI_Finalize();
        return 1;
    }
    /* Not collective: each rank looks these up itself (the same everywhere). */
    if (any((end_time < 0.0 && failed(houle_end_time(sim, &end_time), "houle_end_time")) ||
            failed(houle_probe_index(sim, "p1", &i_p1), "houle_probe_index(p1)") ||
            failed(houle_probe_index(sim, "front", &i_front), "houle_probe_index(front)"))) {
        rc = 1;
        goto done;
    }
    if (print_ranks(sim, "start")) {
        rc = 1;
        goto done;
    }
    if (rank == 0) {
        csv = fopen(csv_path, "w");
        if (csv == NULL) {
            perror(csv_path);
        }
    }
    if (any(rank == 0 && csv == NULL)) {
        rc = 1;
        goto done;
    }
    if (rank == 0) {
        fprintf(csv, "time,p1,front\n");
        printf("%10s %14s %10s\n", "t (s)", "p1 (Pa)", "front (m)");
    }

    for (k = 0;; ++k) {
        double target = (double)k * interval;
        double mine[3] = {NAN, NAN, NAN}; /* t, p1, front */
        double root[3];
        int bad, differ;
        if (target > end_time * (1.0 + 1e-12)) {
            break;
        }
        /* houle_advance and the probes are collective: every rank makes every call, in
         * the same order, whatever happened before (no short-circuit). */
        bad = failed(houle_advance(sim, target), "houle_advance");
        bad |= failed(houle_time(sim, &mine[0]), "houle_time");
        bad |= failed(houle_probe_by_index(sim, i_p1, &mine[1]), "houle_probe_by_index(p1)");
        bad |= failed(houle_probe_by_index(sim, i_front, &mine[2]),
                      "houle_probe_by_index(front)");
        /* every rank's values must be rank 0's, bit for bit */
        memcpy(root, mine, sizeof root);
        MPI_Bcast(root, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        differ = memcmp(root, mine, sizeof root) != 0;
        if (differ) {
            fprintf(stderr,
                    "mpi_dam_break (rank %d): at target %.17g s, (t, p1, front) = (%.17g, "
                    "%.17g, %.17g) but rank 0 has (%.17g, %.17g, %.17g)\n",
                    rank, target, mine[0], mine[1], mine[2], root[0], root[1], root[2]);
        }
        if (any(bad || differ)) {
            rc = 1;
            break;
        }
        ++samples;
        if (rank == 0) {
            printf("%10.4f %14.3f %10.5f\n", mine[0], mine[1], mine[2]);
            /* %.17g: the CSV round-trips every double exactly */
            fprintf(csv, "%.17g,%.17g,%.17g\n", mine[0], mine[1], mine[2]);
        }
    }

    if (rank == 0 && fclose(csv) != 0) {
        perror(csv_path);
        rc = 1;
    }
    if (any(rc) || print_ranks(sim, "end")) {
        rc = 1;
        goto done;
    }
    if (rank == 0) {
        int64_t steps = 0;
        if (!failed(houle_step_count(sim, &steps), "houle_step_count")) {
            fprintf(stderr,
                    "mpi_dam_break: %ld steps to t = %g s on %d ranks; probe values equal on "
                    "every rank at all %ld samples; wrote %s\n",
                    (long)steps, end_time, size, samples, csv_path);
        }
    }
done:
    houle_destroy(sim); /* collective; before MPI_Finalize */
    MPI_Finalize();
    return rc;
}
