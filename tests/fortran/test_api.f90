!> test_api_f: every public procedure of module houle (include/houle.f90), on its success
!> path and on error paths through the optional status argument.
!>
!>   test_api_f SCENE.toml        (scenes/dam_break.toml)
!>
!> tests/header.rs checks that this file calls every public procedure of the module.
program test_api
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_associated, c_double, &
        c_int32_t, c_int64_t
    use houle
    implicit none

    integer :: checks = 0, failures = 0
    type(c_ptr) :: sim = c_null_ptr, small = c_null_ptr, bad = c_null_ptr, null_sim = c_null_ptr
    type(c_ptr) :: resumed = c_null_ptr
    character(len=4096) :: scene_path
    character(len=:), allocatable :: name
    character(len=1), parameter :: nl = new_line('a')
    real(c_double) :: t, dt, dt2, t_end, value, p1, front, short(2), x_lo, x_hi, pforce(3)
    real(c_double), allocatable :: xy(:), xy2(:, :), uv(:), uv2(:, :), rho(:), p(:), values(:)
    integer(c_int32_t) :: dim, np, i_p1, i_front, i_eta, idx
    integer(c_int64_t) :: n, steps, i, short_ids(3)
    integer(c_int64_t), allocatable :: ids(:)
    logical, allocatable :: seen(:)
    logical :: failed, permutation
    integer :: st

    if (command_argument_count() /= 1) then
        print '(a)', 'usage: test_api_f SCENE.toml'
        stop 2
    end if
    call get_command_argument(1, scene_path)

    ! ---- strings ----
    call check(len(houle_version()) >= 5, 'houle_version() looks like MAJOR.MINOR.PATCH')
    call check(index_of(houle_version(), '.') > 0, 'houle_version() has a dot')
    call check(houle_last_error_message() == '', 'no message before the first failure')
    call check(houle_status_name(HOULE_OK) == 'HOULE_OK', 'status name of HOULE_OK')
    call check(houle_status_name(HOULE_ERR_NULL_ARGUMENT) == 'HOULE_ERR_NULL_ARGUMENT', 'name 1')
    call check(houle_status_name(HOULE_ERR_INVALID_ARGUMENT) == 'HOULE_ERR_INVALID_ARGUMENT', &
        'name 2')
    call check(houle_status_name(HOULE_ERR_SCENE) == 'HOULE_ERR_SCENE', 'name 3')
    call check(houle_status_name(HOULE_ERR_IO) == 'HOULE_ERR_IO', 'name 4')
    call check(houle_status_name(HOULE_ERR_UNSTABLE) == 'HOULE_ERR_UNSTABLE', 'name 5')
    call check(houle_status_name(HOULE_ERR_MPI) == 'HOULE_ERR_MPI', 'name 6')
    call check(houle_status_name(HOULE_ERR_PANIC) == 'HOULE_ERR_PANIC', 'name 7')
    call check(houle_status_name(HOULE_ERR_BUFFER_TOO_SHORT) == 'HOULE_ERR_BUFFER_TOO_SHORT', &
        'name 8')
    call check(houle_status_name(HOULE_ERR_NOT_FOUND) == 'HOULE_ERR_NOT_FOUND', 'name 9')
    call check(houle_status_name(77) == 'HOULE_UNKNOWN_STATUS', 'unknown status name')

    ! ---- create: errors ----
    call houle_create('/nonexistent/scene.toml', bad, status=st)
    call expect(st, HOULE_ERR_IO, '/nonexistent/scene.toml', 'houle_create, missing file')
    call check(.not. c_associated(bad), 'handle untouched after a failed create')
    call houle_create_from_toml('dim = = 2', bad, status=st)
    call expect(st, HOULE_ERR_SCENE, 'TOML parse error', 'houle_create_from_toml, bad TOML')
    call houle_create_from_toml(small_scene('-0.05', '0.1'), bad, status=st)
    call expect(st, HOULE_ERR_SCENE, 'numerics.dx = -0.05', 'houle_create_from_toml, dx < 0')
    call check(.not. c_associated(bad), 'handle untouched after a failed create')

    ! ---- create_mpi without MPI_Init: HOULE_ERR_MPI, whether or not libhoule was built with
    ! MPI (without the feature: "built without MPI"; with it: "MPI is not initialised") ----
    call houle_create_mpi(scene_path, 0, bad, status=st)
    call expect(st, HOULE_ERR_MPI, 'houle_create_mpi: ', 'houle_create_mpi without MPI_Init')
    call houle_create_mpi_from_toml(small_scene('0.05', '0.1'), 0, bad, status=st)
    call expect(st, HOULE_ERR_MPI, 'houle_create_mpi_from_toml: ', &
        'houle_create_mpi_from_toml without MPI_Init')
    call check(.not. c_associated(bad), 'handle untouched after a failed create_mpi')

    ! ---- NULL handle: each call gives HOULE_ERR_NULL_ARGUMENT ----
    t = -1
    call houle_time(null_sim, t, status=st)
    call expect(st, HOULE_ERR_NULL_ARGUMENT, 'sim is NULL', 'houle_time(NULL)')
    call check(t == -1, 'output untouched on failure')
    call houle_step(null_sim, dt, status=st)
    call expect(st, HOULE_ERR_NULL_ARGUMENT, 'houle_step: sim is NULL', 'houle_step(NULL)')
    call houle_advance(null_sim, 1.0_c_double, status=st)
    call expect(st, HOULE_ERR_NULL_ARGUMENT, 'sim is NULL', 'houle_advance(NULL)')
    call houle_destroy(null_sim) ! a no-op

    ! ---- create from a file and from text ----
    call houle_create(scene_path, sim, status=st)
    call expect(st, HOULE_OK, '', 'houle_create')
    call houle_create(trim(scene_path)//'    ', small) ! trailing blanks are stripped
    call check(c_associated(small), 'create with trailing blanks and no status')
    call houle_destroy(small)
    call check(.not. c_associated(small), 'houle_destroy nullifies the handle')
    call houle_create_from_toml(small_scene('0.05', '0.1'), small, status=st)
    call expect(st, HOULE_OK, '', 'houle_create_from_toml')

    ! ---- state ----
    call houle_dim(sim, dim)
    call check(dim == 2, 'houle_dim')
    call houle_particle_count(sim, n, status=st)
    call check(st == HOULE_OK .and. n == 5000, 'houle_particle_count')
    call houle_time(sim, t)
    call check(t == 0, 'houle_time at start')
    call houle_dt(sim, dt)
    call check(dt == 0, 'houle_dt before the first step')
    call houle_end_time(sim, t_end)
    call check(t_end == 2, 'houle_end_time')
    call houle_step_count(sim, steps)
    call check(steps == 0, 'houle_step_count at start')
    failed = .true.
    call houle_has_failed(sim, failed)
    call check(.not. failed, 'houle_has_failed at start')

    ! ---- fields, rank 1 and rank 2 ----
    allocate (xy(2*n), xy2(2, n), uv(2*n), uv2(2, n), rho(n), p(n))
    call houle_get_positions(sim, xy, status=st)
    call check(st == HOULE_OK, 'houle_get_positions (rank 1)')
    call houle_get_positions(sim, xy2)
    call check(all(reshape(xy2, [2*n]) == xy), 'rank-2 positions = rank-1 positions')
    call check(all(xy2(1, :) > 0 .and. xy2(1, :) < 1.2_c_double), 'x inside the column')
    call check(all(xy2(2, :) > 0 .and. xy2(2, :) < 0.6_c_double), 'y inside the column')
    call houle_get_velocities(sim, uv)
    call houle_get_velocities(sim, uv2, status=st)
    call check(st == HOULE_OK .and. all(uv == 0) .and. all(uv2 == 0), 'fluid at rest')
    call houle_set_velocities(sim, uv) ! the same values: nothing changes
    call houle_set_positions(sim, xy) ! the same values: nothing changes
    call houle_set_positions(sim, short, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'x has 2 values', 'houle_set_positions, short')
    call houle_set_velocities(sim, short, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'uv has 2 values', 'houle_set_velocities, short')
    call houle_get_densities(sim, rho)
    call check(all(abs(rho/1000 - 1) < 0.01_c_double), 'houle_get_densities')
    call houle_get_pressures(sim, p, status=st)
    call check(st == HOULE_OK .and. all(p > -1 .and. p < 6200), 'houle_get_pressures')
    call houle_get_vorticity(sim, p, status=st)
    call check(st == HOULE_OK .and. all(p == 0), 'houle_get_vorticity: fluid at rest')
    short = -42
    call houle_get_positions(sim, short, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'xy has room for 2 values', 'short positions')
    call houle_get_velocities(sim, xy2(:, 1:10), status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, '10000 are needed', 'short velocities')
    call houle_get_densities(sim, short, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'rho', 'short densities')
    call houle_get_pressures(sim, short, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'p has room', 'short pressures')
    call houle_get_vorticity(sim, short, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'w has room', 'short vorticity')
    call check(all(short == -42), 'short buffers untouched')

    ! ---- ids: a permutation of 0 .. n-1 (0-based, as in C) ----
    allocate (ids(n), seen(0:n - 1))
    ids = -1
    call houle_get_ids(sim, ids, status=st)
    call check(st == HOULE_OK, 'houle_get_ids')
    seen = .false.
    permutation = all(ids >= 0 .and. ids < n)
    if (permutation) then
        do i = 1, n
            if (seen(ids(i))) permutation = .false.
            seen(ids(i)) = .true.
        end do
    end if
    call check(permutation .and. all(seen), 'houle_get_ids gives a permutation of 0 .. n-1')
    short_ids = -42
    call houle_get_ids(sim, short_ids, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'ids has room for 3', 'short ids')
    call check(all(short_ids == -42), 'short ids untouched')

    ! ---- slabs of a serial simulation: one slab, the tank [0, 3.2196] along x ----
    x_lo = -7
    x_hi = -7
    call houle_get_slab(sim, x_lo, x_hi, status=st)
    call check(st == HOULE_OK .and. x_lo == 0 .and. x_hi == 3.2196_c_double, &
        'houle_get_slab of a serial simulation is the tank')
    call houle_set_slab(sim, -1.0_c_double, 10.0_c_double, status=st)
    call expect(st, HOULE_OK, '', 'houle_set_slab wider than the tank')
    call houle_get_slab(sim, x_lo, x_hi)
    call check(x_lo == -1 .and. x_hi == 10, 'houle_get_slab after houle_set_slab')
    call houle_set_slab(sim, 0.5_c_double, 3.2196_c_double, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'do not tile the tank', &
        'houle_set_slab not reaching the tank''s minimum')
    call houle_set_slab(sim, 0.0_c_double, 3.0_c_double, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'the last slab ends at 3', &
        'houle_set_slab not reaching the tank''s maximum')
    call houle_get_slab(sim, x_lo, x_hi)
    call check(x_lo == -1 .and. x_hi == 10, 'slab unchanged after a failed houle_set_slab')
    call houle_set_slab(sim, 0.0_c_double, 3.2196_c_double) ! the tank itself, no status
    call houle_get_slab(sim, x_lo, x_hi)
    call check(x_lo == 0 .and. x_hi == 3.2196_c_double, 'houle_set_slab back to the tank')

    ! ---- probes (1-based indices; the scene has p1 first, then front and eta) ----
    call houle_probe_count(sim, np)
    call check(np >= 3, 'houle_probe_count')
    allocate (values(np))
    call houle_probe_index(sim, 'p1', i_p1)
    call houle_probe_index(sim, 'front  ', i_front) ! trailing blanks are stripped
    call houle_probe_index(sim, 'eta', i_eta, status=st)
    call check(st == HOULE_OK .and. i_p1 == 1 .and. i_front > i_p1 .and. i_eta > i_front &
        .and. i_eta <= np, 'houle_probe_index is 1-based')
    call houle_probe_name(sim, i_front, name)
    call check(name == 'front' .and. len(name) == 5, 'houle_probe_name')
    call houle_probe_name(sim, i_eta, name, status=st)
    call check(st == HOULE_OK .and. name == 'eta', 'houle_probe_name (eta)')
    idx = -5
    call houle_probe_index(sim, 'p9', idx, status=st)
    call expect(st, HOULE_ERR_NOT_FOUND, 'no probe named `p9`', 'unknown probe name')
    call check(idx == -5, 'index untouched on failure')
    call houle_probe(sim, 'nope', value, status=st)
    call expect(st, HOULE_ERR_NOT_FOUND, 'front, eta', 'houle_probe, unknown name')
    call houle_probe_by_index(sim, 0_c_int32_t, value, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'out of range', 'houle_probe_by_index(0)')
    call houle_probe_by_index(sim, np + 1, value, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'out of range', 'houle_probe_by_index(n + 1)')
    call houle_probe_name(sim, np + 9, name, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'out of range', 'houle_probe_name(n + 9)')
    call check(name == 'eta', 'name untouched on failure')
    call houle_get_probe_values(sim, short, status=st)
    call expect(st, HOULE_ERR_BUFFER_TOO_SHORT, 'values has room for 2', 'short probe values')

    ! ---- stepping ----
    call houle_step(sim, dt)
    call check(dt > 1.0e-6_c_double .and. dt < 1.0e-3_c_double, 'houle_step dt')
    call houle_step(sim)
    call houle_dt(sim, dt2)
    call check(dt2 > 0, 'houle_step without dt_taken')
    call houle_step_limited(sim, 1.0e-6_c_double, dt2, status=st)
    call check(st == HOULE_OK .and. dt2 == 1.0e-6_c_double, 'houle_step_limited')
    call houle_step_limited(sim, 0.0_c_double, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'dt_max = 0', 'houle_step_limited(0)')
    call houle_advance(sim, 0.01_c_double)
    call houle_time(sim, t, status=st)
    call check(st == HOULE_OK .and. t == 0.01_c_double, 'houle_advance lands on t_end')
    call houle_advance(sim, 0.0_c_double, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'before the current time', 'advance backwards')
    call houle_step_count(sim, steps, status=st)
    call check(st == HOULE_OK .and. steps > 10, 'houle_step_count after advance')

    call houle_probe(sim, 'p1', p1)
    call houle_probe(sim, 'front', front, status=st)
    call houle_get_probe_values(sim, values)
    call check(st == HOULE_OK .and. values(i_p1) == p1 .and. values(i_front) == front, &
        'houle_get_probe_values(i) = houle_probe(name)')
    call houle_probe_by_index(sim, i_front, value)
    call check(value == front .and. front > 1.19_c_double .and. front < 1.3_c_double, &
        'houle_probe_by_index')

    ! ---- a step after an instability ----
    call houle_destroy(small)
    call houle_create_from_toml(small_scene('0.05', '1e-12'), small)
    dt = -1
    call houle_step(small, dt, status=st)
    call expect(st, HOULE_ERR_UNSTABLE, 'density_drift_limit', 'step into an instability')
    call houle_step(small, dt, status=st)
    call expect(st, HOULE_ERR_UNSTABLE, 'failed earlier', 'step after an instability')
    call check(dt == -1, 'dt untouched on failure')
    call houle_has_failed(small, failed, status=st)
    call check(st == HOULE_OK .and. failed, 'houle_has_failed after an instability')

    ! ---- checkpoint and restart: save, load, both go on bit for bit ----
    call houle_save(sim, 'test_api_f.houle')
    call houle_load('test_api_f.houle', resumed, status=st)
    call check(st == HOULE_OK .and. c_associated(resumed), 'houle_load')
    call houle_time(sim, t)
    call houle_time(resumed, t_end)
    call check(t == t_end, 'houle_load: the same time')
    call houle_advance(sim, t + 0.002_c_double)
    call houle_advance(resumed, t + 0.002_c_double)
    call houle_probe(sim, 'front', p1)
    call houle_probe(resumed, 'front', value)
    call check(p1 == value, 'houle_load: the same front after 2 ms')
    call houle_destroy(resumed)
    call houle_save(sim, '/nonexistent/dir/c.houle', status=st)
    call expect(st, HOULE_ERR_IO, '/nonexistent/dir/c.houle', 'houle_save, unwritable path')
    call houle_load('/nonexistent/c.houle', resumed, status=st)
    call expect(st, HOULE_ERR_IO, '/nonexistent/c.houle', 'houle_load, missing file')
    call check(.not. c_associated(resumed), 'handle untouched after a failed load')
    call houle_load_mpi('test_api_f.houle', 0, resumed, status=st)
    call expect(st, HOULE_ERR_MPI, 'houle_load_mpi: ', 'houle_load_mpi without MPI_Init')

    ! ---- warnings (valid but doubtful values; none in the dam break) ----
    np = -1
    call houle_warning_count(sim, np)
    call check(np == 0, 'houle_warning_count: none for the dam break')
    call houle_destroy(small)
    call houle_create_from_toml(replace_once(small_scene('0.05', '0.5'), '-9.81', '-1e9'), small)
    call houle_warning_count(small, np, status=st)
    call check(st == HOULE_OK .and. np >= 1, 'houle_warning_count: |g| = 1e9')
    call houle_warning_message(small, 1_c_int32_t, name)
    call check(index_of(name, 'fluid.gravity') > 0, 'houle_warning_message names fluid.gravity')
    call houle_warning_message(small, np + 1, name, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'out of range', 'houle_warning_message(n + 1)')
    call check(index_of(name, 'fluid.gravity') > 0, 'message untouched on failure')

    ! ---- the wavemaker driven by the host, and the in-run analyses ----
    call houle_destroy(small)
    call houle_create_from_toml(small_scene('0.05', '0.5')//'[wavemaker]'//nl// &
        'motion = "host"'//nl, small)
    call houle_step(small, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'houle_set_wavemaker', 'a step without the paddle')
    call houle_set_wavemaker(small, -0.01_c_double, 0.0_c_double, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'tank.min[0]', 'houle_set_wavemaker behind the tank')
    call houle_set_wavemaker(small, 0.001_c_double, 0.01_c_double)
    call houle_step(small, dt)
    call houle_get_wavemaker(small, x_lo, x_hi)
    call check(x_lo == 0.001_c_double + 0.01_c_double*dt .and. x_hi == 0.01_c_double, &
        'houle_get_wavemaker after a host step')
    call houle_reflection(small, 'R', value, x_lo, x_hi, status=st)
    call expect(st, HOULE_ERR_INVALID_ARGUMENT, 'no analysis "R"', 'houle_reflection, no analysis')
    call houle_plate_force(small, 'plate', pforce, value, status=st)
    call expect(st, HOULE_ERR_NOT_FOUND, 'no plate named', 'houle_plate_force, no plate')
    call houle_plate_force_parts(small, 'plate', pforce, pforce, status=st)
    call expect(st, HOULE_ERR_NOT_FOUND, 'no plate named', 'houle_plate_force_parts, no plate')

    call houle_destroy(small)
    call houle_destroy(sim)
    call houle_destroy(sim) ! now a null handle: a no-op

    print '(i0, a, i0, a)', checks - failures, ' passed, ', failures, ' failed'
    if (failures /= 0) error stop 1

contains

    subroutine check(ok, what)
        logical, intent(in) :: ok
        character(len=*), intent(in) :: what
        checks = checks + 1
        if (.not. ok) then
            failures = failures + 1
            print '(a)', 'FAIL '//what
        end if
    end subroutine check

    !> Checks a status and that the last message contains `needle`.
    subroutine expect(got, want, needle, what)
        integer, intent(in) :: got, want
        character(len=*), intent(in) :: needle, what
        character(len=:), allocatable :: message
        message = houle_last_error_message()
        checks = checks + 1
        if (got /= want) then
            failures = failures + 1
            print '(a)', 'FAIL '//what//': got '//houle_status_name(got)//', expected '// &
                houle_status_name(want)//' ('//message//')'
        else if (want /= HOULE_OK .and. index_of(message, needle) == 0) then
            failures = failures + 1
            print '(a)', 'FAIL '//what//': message "'//message//'" does not mention "'//needle//'"'
        else if (want /= HOULE_OK) then
            print '(a)', 'ok   '//what//': '//houle_status_name(got)//': '//message
        end if
    end subroutine expect

    pure integer function index_of(s, sub)
        character(len=*), intent(in) :: s, sub
        index_of = index(s, sub)
    end function index_of

    !> A 16-particle scene with dx and the density-drift limit substituted.
    !> `s` with the first `from` replaced by `to`.
    function replace_once(s, from, to) result(r)
        character(len=*), intent(in) :: s, from, to
        character(len=:), allocatable :: r
        integer :: k
        k = index(s, from)
        if (k == 0) then
            r = s
        else
            r = s(1:k - 1)//to//s(k + len(from):)
        end if
    end function replace_once

    function small_scene(dx, drift) result(s)
        character(len=*), intent(in) :: dx, drift
        character(len=:), allocatable :: s
        s = 'dim = 2'//nl//'end_time = 1.0'//nl// &
            '[fluid]'//nl//'gravity = [0.0, -9.81]'//nl//'reference_depth = 0.2'//nl// &
            '[numerics]'//nl//'dx = '//dx//nl//'density_drift_limit = '//drift//nl// &
            '[tank]'//nl//'min = [0.0, 0.0]'//nl//'max = [1.0, 0.5]'//nl// &
            'walls = ["left", "right", "bottom"]'//nl// &
            '[[fluid_box]]'//nl//'min = [0.0, 0.0]'//nl//'max = [0.2, 0.2]'//nl// &
            '[[probe]]'//nl//'name = "p1"'//nl//'kind = "pressure"'//nl// &
            'position = [1.0, 0.05]'//nl
    end function small_scene
end program test_api
