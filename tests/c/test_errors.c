/*
 * test_errors: bad input from C gets a status and a message, never a crash.
 *
 *   test_errors SCENE.toml
 *
 * Each case checks the status, that the message names the problem, and that outputs
 * were left untouched. SCENE.toml is any valid scene file (scenes/dam_break.toml).
 */
#include "expect.h"
#include "houle.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A small valid scene (16 particles) with `dx` and `drift` substituted. */
static void small_scene(char *buf, size_t len, const char *dx, const char *drift)
{
    snprintf(buf, len,
             "dim = 2\n"
             "end_time = 1.0\n"
             "[fluid]\n"
             "gravity = [0.0, -9.81]\n"
             "reference_depth = 0.2\n"
             "[numerics]\n"
             "dx = %s\n"
             "density_drift_limit = %s\n"
             "[tank]\n"
             "min = [0.0, 0.0]\n"
             "max = [1.0, 0.5]\n"
             "walls = [\"left\", \"right\", \"bottom\"]\n"
             "[[fluid_box]]\n"
             "min = [0.0, 0.0]\n"
             "max = [0.2, 0.2]\n"
             "[[probe]]\n"
             "name = \"p1\"\n"
             "kind = \"pressure\"\n"
             "position = [1.0, 0.05]\n"
             "[[probe]]\n"
             "name = \"front\"\n"
             "kind = \"front\"\n",
             dx, drift);
}

int main(int argc, char **argv)
{
    char scene[2048];
    houle_sim *const sentinel = (houle_sim *)&failures; /* never dereferenced */
    houle_sim *sim = sentinel;
    houle_sim *good = NULL;
    double value = -1.0, dt = -1.0, t = -1.0, x_lo = -7.0, x_hi = -7.0;
    int32_t index = -7, failed = -1;
    int64_t n = -1;
    double buf[64];
    int64_t ids[64];
    int mpi_build;
    houle_status null_want;
    const char *no_mpi;
    char name[4];
    int i;

    if (argc != 2) {
        fprintf(stderr, "usage: %s SCENE.toml\n", argv[0]);
        return 2;
    }

    /* Before any failure the message is "" (never NULL). */
    TRUE(houle_last_error_message() != NULL && houle_last_error_message()[0] == '\0');
    TRUE(strcmp(houle_status_name(12345), "HOULE_UNKNOWN_STATUS") == 0);
    TRUE(strcmp(houle_status_name(-1), "HOULE_UNKNOWN_STATUS") == 0);

    /* NULL out-pointers and NULL strings */
    EXPECT(houle_create(argv[1], NULL), HOULE_ERR_NULL_ARGUMENT, "out is NULL");
    EXPECT(houle_create(NULL, &sim), HOULE_ERR_NULL_ARGUMENT, "scene_path is NULL");
    EXPECT(houle_create_from_toml(NULL, &sim), HOULE_ERR_NULL_ARGUMENT, "scene_toml is NULL");
    TRUE(sim == sentinel);

    /* missing file */
    EXPECT(houle_create("/nonexistent/dir/scene.toml", &sim), HOULE_ERR_IO,
           "/nonexistent/dir/scene.toml");
    TRUE(sim == sentinel);
    /* not UTF-8 */
    EXPECT(houle_create("\xff\xfe.toml", &sim), HOULE_ERR_INVALID_ARGUMENT, "UTF-8");
    TRUE(sim == sentinel);

    /* malformed TOML */
    EXPECT(houle_create_from_toml("dim = = 2\n[fluid", &sim), HOULE_ERR_SCENE, "line 1");
    EXPECT(houle_create_from_toml("dim = 2\nend_time = 1.0\n", &sim), HOULE_ERR_SCENE,
           "missing field");
    small_scene(scene, sizeof scene, "0.05\nkernal = \"gaussian\"", "0.1");
    EXPECT(houle_create_from_toml(scene, &sim), HOULE_ERR_SCENE, "kernal");
    TRUE(sim == sentinel);

    /* impossible scenes: dx <= 0 */
    small_scene(scene, sizeof scene, "0.0", "0.1");
    EXPECT(houle_create_from_toml(scene, &sim), HOULE_ERR_SCENE, "numerics.dx");
    small_scene(scene, sizeof scene, "-0.01", "0.1");
    EXPECT(houle_create_from_toml(scene, &sim), HOULE_ERR_SCENE, "numerics.dx = -0.01");
    TRUE(sim == sentinel);

    /* The MPI creates without MPI_Init: HOULE_ERR_MPI whether or not libhoule was built
     * with MPI ("built without MPI", or "MPI is not initialised"). Which build this is,
     * the message tells. */
    EXPECT(houle_create_mpi(argv[1], 0, &sim), HOULE_ERR_MPI, "houle_create_mpi: ");
    mpi_build = strstr(houle_last_error_message(), "built without MPI") == NULL;
    no_mpi = mpi_build ? "MPI is not initialised" : "built without MPI";
    printf("     (libhoule built %s MPI)\n", mpi_build ? "with" : "without");
    EXPECT(houle_create_mpi(argv[1], 0, &sim), HOULE_ERR_MPI, no_mpi);
    small_scene(scene, sizeof scene, "0.05", "0.1");
    EXPECT(houle_create_mpi_from_toml(scene, 0, &sim), HOULE_ERR_MPI, no_mpi);
    /* bad arguments: without the MPI feature they are checked first; with it, the MPI
     * environment is checked first (see test_mpi_faults.c for them with MPI running) */
    null_want = mpi_build ? HOULE_ERR_MPI : HOULE_ERR_NULL_ARGUMENT;
    EXPECT(houle_create_mpi(NULL, 0, &sim), null_want,
           mpi_build ? no_mpi : "scene_path is NULL");
    EXPECT(houle_create_mpi(argv[1], 0, NULL), null_want, mpi_build ? no_mpi : "out is NULL");
    EXPECT(houle_create_mpi_from_toml(NULL, 0, &sim), null_want,
           mpi_build ? no_mpi : "scene_toml is NULL");
    EXPECT(houle_create_mpi_from_toml(scene, 0, NULL), null_want,
           mpi_build ? no_mpi : "out is NULL");
    EXPECT(houle_create_mpi("/nonexistent/dir/scene.toml", 0, &sim),
           mpi_build ? HOULE_ERR_MPI : HOULE_ERR_IO,
           mpi_build ? no_mpi : "/nonexistent/dir/scene.toml");
    TRUE(sim == sentinel);

    /* NULL handle, for every kind of call */
    EXPECT(houle_step(NULL, &dt), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_step_limited(NULL, 1e-3, &dt), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_advance(NULL, 1.0), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_time(NULL, &t), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_dt(NULL, &dt), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_end_time(NULL, &t), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_step_count(NULL, &n), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_has_failed(NULL, &failed), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_dim(NULL, &index), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_particle_count(NULL, &n), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_positions(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_velocities(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_densities(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_pressures(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_vorticity(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_plate_force_parts(NULL, "plate", buf, buf + 3), HOULE_ERR_NULL_ARGUMENT,
           "sim is NULL");
    EXPECT(houle_probe_count(NULL, &index), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_probe_index(NULL, "p1", &index), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_probe_name(NULL, 0, name, 4), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_probe(NULL, "p1", &value), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_probe_by_index(NULL, 0, &value), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_probe_values(NULL, buf, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_ids(NULL, ids, 64), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_set_slab(NULL, 0.0, 1.0), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    EXPECT(houle_get_slab(NULL, &x_lo, &x_hi), HOULE_ERR_NULL_ARGUMENT, "sim is NULL");
    houle_destroy(NULL); /* a no-op */
    TRUE(dt == -1.0 && t == -1.0 && n == -1 && index == -7 && failed == -1 && value == -1.0);
    TRUE(x_lo == -7.0 && x_hi == -7.0);

    /* a good handle, then bad arguments on it */
    small_scene(scene, sizeof scene, "0.05", "0.1");
    EXPECT(houle_create_from_toml(scene, &good), HOULE_OK, NULL);
    if (good == NULL) {
        fprintf(stderr, "FAIL: cannot go on without a handle\n");
        return 1;
    }
    EXPECT(houle_time(good, NULL), HOULE_ERR_NULL_ARGUMENT, "t is NULL");
    EXPECT(houle_step(good, NULL), HOULE_ERR_NULL_ARGUMENT, "dt_taken is NULL");
    EXPECT(houle_particle_count(good, NULL), HOULE_ERR_NULL_ARGUMENT, "n is NULL");
    EXPECT(houle_get_positions(good, NULL, 64), HOULE_ERR_NULL_ARGUMENT, "xy is NULL");
    EXPECT(houle_probe(good, NULL, &value), HOULE_ERR_NULL_ARGUMENT, "name is NULL");
    EXPECT(houle_probe(good, "p1", NULL), HOULE_ERR_NULL_ARGUMENT, "value is NULL");
    EXPECT(houle_get_slab(good, NULL, &x_hi), HOULE_ERR_NULL_ARGUMENT, "x_lo is NULL");
    EXPECT(houle_get_slab(good, &x_lo, NULL), HOULE_ERR_NULL_ARGUMENT, "x_hi is NULL");
    EXPECT(houle_get_ids(good, NULL, 64), HOULE_ERR_NULL_ARGUMENT, "ids is NULL");
    TRUE(x_lo == -7.0 && x_hi == -7.0);

    /* slabs of a serial simulation: the one slab must cover the tank [0, 1] along x; a
     * failed houle_set_slab leaves the slab as it was */
    EXPECT(houle_set_slab(good, 0.2, 1.0), HOULE_ERR_INVALID_ARGUMENT,
           "the first slab starts at 0.2 > the tank's minimum 0");
    EXPECT(houle_set_slab(good, 0.0, 0.9), HOULE_ERR_INVALID_ARGUMENT,
           "the last slab ends at 0.9 < the tank's maximum 1");
    EXPECT(houle_set_slab(good, 0.5, 0.5), HOULE_ERR_INVALID_ARGUMENT, "x_lo = 0.5 >= x_hi");
    EXPECT(houle_set_slab(good, 1.0, 0.0), HOULE_ERR_INVALID_ARGUMENT, "do not tile the tank");
    EXPECT(houle_set_slab(good, NAN, 1.0), HOULE_ERR_INVALID_ARGUMENT, "NaN");
    EXPECT(houle_set_slab(good, 0.0, NAN), HOULE_ERR_INVALID_ARGUMENT, "NaN");
    EXPECT(houle_get_slab(good, &x_lo, &x_hi), HOULE_OK, NULL);
    TRUE(x_lo == 0.0 && x_hi == 1.0);
    EXPECT(houle_set_slab(good, -0.5, 2.0), HOULE_OK, NULL);
    EXPECT(houle_get_slab(good, &x_lo, &x_hi), HOULE_OK, NULL);
    TRUE(x_lo == -0.5 && x_hi == 2.0);
    EXPECT(houle_set_slab(good, 0.0, 1.0), HOULE_OK, NULL);

    /* unknown probe names and indices */
    EXPECT(houle_probe(good, "p9", &value), HOULE_ERR_NOT_FOUND, "no probe named `p9`");
    EXPECT(houle_probe(good, "p9", &value), HOULE_ERR_NOT_FOUND, "p1, front");
    EXPECT(houle_probe_index(good, "P1", &index), HOULE_ERR_NOT_FOUND, "`P1`");
    EXPECT(houle_probe(good, "p1 ", &value), HOULE_ERR_NOT_FOUND, "`p1 `");
    EXPECT(houle_probe_by_index(good, 2, &value), HOULE_ERR_INVALID_ARGUMENT, "probe index 2");
    EXPECT(houle_probe_by_index(good, -1, &value), HOULE_ERR_INVALID_ARGUMENT,
           "probe index -1");
    EXPECT(houle_probe_name(good, 5, name, 4), HOULE_ERR_INVALID_ARGUMENT, "probe index 5");
    EXPECT(houle_probe(good, "\xc3\x28", &value), HOULE_ERR_INVALID_ARGUMENT, "UTF-8");
    TRUE(index == -7 && value == -1.0);

    /* short buffers: an error, nothing written */
    EXPECT(houle_particle_count(good, &n), HOULE_OK, NULL);
    TRUE(n == 16);
    for (i = 0; i < 64; ++i) {
        buf[i] = -42.0;
    }
    EXPECT(houle_get_positions(good, buf, 2 * n - 1), HOULE_ERR_BUFFER_TOO_SHORT,
           "xy has room for 31 values");
    EXPECT(houle_get_velocities(good, buf, 3), HOULE_ERR_BUFFER_TOO_SHORT, "32 are needed");
    EXPECT(houle_get_densities(good, buf, n - 1), HOULE_ERR_BUFFER_TOO_SHORT, "rho");
    EXPECT(houle_get_pressures(good, buf, 0), HOULE_ERR_BUFFER_TOO_SHORT, "p has room for 0");
    EXPECT(houle_get_vorticity(good, buf, n - 1), HOULE_ERR_BUFFER_TOO_SHORT,
           "particle_count");
    EXPECT(houle_get_vorticity(good, NULL, n), HOULE_ERR_NULL_ARGUMENT, "w");
    for (i = 0; i < 64; ++i) {
        ids[i] = -42;
    }
    EXPECT(houle_get_ids(good, ids, n - 1), HOULE_ERR_BUFFER_TOO_SHORT,
           "ids has room for 15 values");
    EXPECT(houle_get_ids(good, ids, -1), HOULE_ERR_INVALID_ARGUMENT, "len = -1");
    for (i = 0; i < 64; ++i) {
        TRUE(ids[i] == -42);
    }
    EXPECT(houle_get_ids(good, ids, n), HOULE_OK, NULL);
    for (i = 0; i < n; ++i) {
        TRUE(ids[i] >= 0 && ids[i] < n);
    }
    TRUE(ids[n] == -42);
    EXPECT(houle_get_probe_values(good, buf, 1), HOULE_ERR_BUFFER_TOO_SHORT, "values");
    EXPECT(houle_get_positions(good, buf, -5), HOULE_ERR_INVALID_ARGUMENT, "len = -5");
    EXPECT(houle_probe_name(good, 1, name, 4), HOULE_ERR_BUFFER_TOO_SHORT, "name has room");
    for (i = 0; i < 64; ++i) {
        TRUE(buf[i] == -42.0);
    }
    /* a buffer of exactly the right length is enough */
    EXPECT(houle_get_positions(good, buf, 2 * n), HOULE_OK, NULL);
    for (i = 0; i < 2 * n; ++i) {
        TRUE(buf[i] > 0.0 && buf[i] < 0.2); /* inside the fluid box */
    }
    TRUE(buf[2 * n] == -42.0);
    EXPECT(houle_get_velocities(good, buf, 2 * n), HOULE_OK, NULL);
    EXPECT(houle_get_densities(good, buf, n), HOULE_OK, NULL);
    EXPECT(houle_get_pressures(good, buf, n), HOULE_OK, NULL);
    for (i = 0; i < 64; ++i) {
        buf[i] = -42.0;
    }
    EXPECT(houle_get_probe_values(good, buf, 2), HOULE_OK, NULL);
    TRUE(buf[0] == 0.0 && fabs(buf[1] - 0.175) < 1e-12 && buf[2] == -42.0);
    EXPECT(houle_probe_name(good, 1, name, 0), HOULE_ERR_BUFFER_TOO_SHORT, "6 are needed");
    EXPECT(houle_probe_name(good, 0, name, 3), HOULE_OK, NULL);
    TRUE(strcmp(name, "p1") == 0);

    /* time arguments out of range */
    EXPECT(houle_step_limited(good, 0.0, &dt), HOULE_ERR_INVALID_ARGUMENT, "dt_max = 0");
    EXPECT(houle_step_limited(good, -1.0, &dt), HOULE_ERR_INVALID_ARGUMENT, "dt_max = -1");
    EXPECT(houle_advance(good, NAN), HOULE_ERR_INVALID_ARGUMENT, "t_end = NaN");
    EXPECT(houle_advance(good, INFINITY), HOULE_ERR_INVALID_ARGUMENT, "t_end = inf");
    EXPECT(houle_step(good, &dt), HOULE_OK, NULL);
    EXPECT(houle_advance(good, 0.0), HOULE_ERR_INVALID_ARGUMENT, "before the current time");
    TRUE(dt > 0.0);
    houle_destroy(good);
    good = NULL;

    /* a step after an instability: the first step fails the density-drift check, and
     * every later one fails too; the state stays at t = 0 */
    small_scene(scene, sizeof scene, "0.05", "1e-12");
    EXPECT(houle_create_from_toml(scene, &good), HOULE_OK, NULL);
    if (good == NULL) {
        return 1;
    }
    dt = -1.0;
    EXPECT(houle_step(good, &dt), HOULE_ERR_UNSTABLE, "density_drift_limit");
    EXPECT(houle_step(good, &dt), HOULE_ERR_UNSTABLE, "failed earlier");
    EXPECT(houle_step_limited(good, 1e-5, &dt), HOULE_ERR_UNSTABLE, "failed earlier");
    EXPECT(houle_advance(good, 0.5), HOULE_ERR_UNSTABLE, "cannot go on");
    TRUE(dt == -1.0);
    EXPECT(houle_has_failed(good, &failed), HOULE_OK, NULL);
    TRUE(failed == 1);
    EXPECT(houle_time(good, &t), HOULE_OK, NULL);
    TRUE(t == 0.0);
    /* the last good state can still be read */
    EXPECT(houle_probe(good, "front", &value), HOULE_OK, NULL);
    TRUE(fabs(value - 0.175) < 1e-12);
    houle_destroy(good);

    printf("%d passed, %d failed\n", checks - failures, failures);
    return failures == 0 ? 0 : 1;
}
