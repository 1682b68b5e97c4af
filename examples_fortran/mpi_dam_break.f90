!> mpi_dam_break_f: an MPI host (mpi_f08) that owns the time loop.
!>
!>   mpirun -np N mpi_dam_break_f SCENE.toml OUT.csv [INTERVAL [END_TIME]]
!>
!> The Fortran twin of examples_c/mpi_dam_break.c (libhoule built with MPI: CMake
!> -DHOULE_WITH_MPI=ON). Initialises MPI with MPI_THREAD_FUNNELED, creates the simulation
!> decomposed over MPI_COMM_WORLD (passed as MPI_COMM_WORLD%MPI_VAL), then every INTERVAL
!> seconds (default 0.01 s) until END_TIME (default: the scene's end_time) advances it to
!> that time and reads the wall pressure (probe "p1", Pa) and the surge front (probe
!> "front", m). Each rank checks that its values are bitwise rank 0's. Rank 0 prints them
!> and writes OUT.csv in the format of examples_fortran/dam_break.f90 (header
!> `time,p1,front`, 17 significant digits). The particles and the slab of each rank are
!> printed at the start and at the end.
program mpi_dam_break
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_double, c_int32_t, c_int64_t
    use, intrinsic :: iso_fortran_env, only: error_unit
    use mpi_f08
    use houle
    implicit none

    type(c_ptr) :: sim = c_null_ptr
    character(len=4096) :: scene_path, csv_path, arg
    real(c_double) :: interval, end_time, target, mine(3), root(3)
    integer(c_int32_t) :: i_p1, i_front
    integer(c_int64_t) :: k, steps, samples
    integer :: nargs, ios, unit, st, provided, rank, nranks, rc
    logical :: bad, differ

    call MPI_Init_thread(MPI_THREAD_FUNNELED, provided)
    call MPI_Comm_rank(MPI_COMM_WORLD, rank)
    call MPI_Comm_size(MPI_COMM_WORLD, nranks)
    if (provided < MPI_THREAD_FUNNELED) then
        if (rank == 0) write (error_unit, '(a)') &
            'mpi_dam_break_f: the MPI library gives a thread level below MPI_THREAD_FUNNELED'
        call quit(1)
    end if

    nargs = command_argument_count()
    if (nargs < 2 .or. nargs > 4) then
        if (rank == 0) write (error_unit, '(a)') &
            'usage: mpirun -np N mpi_dam_break_f SCENE.toml OUT.csv [INTERVAL [END_TIME]]'
        call quit(2)
    end if
    call get_command_argument(1, scene_path)
    call get_command_argument(2, csv_path)
    interval = 0.01_c_double
    end_time = -1
    ios = 0
    if (nargs >= 3) then
        call get_command_argument(3, arg)
        read (arg, *, iostat=ios) interval
        if (ios == 0 .and. .not. (interval > 0)) ios = 1
    end if
    if (ios == 0 .and. nargs >= 4) then
        call get_command_argument(4, arg)
        read (arg, *, iostat=ios) end_time
        if (ios == 0 .and. .not. (end_time > 0)) ios = 1
    end if
    if (ios /= 0) then
        if (rank == 0) write (error_unit, '(a)') &
            'mpi_dam_break_f: INTERVAL and END_TIME must be positive numbers'
        call quit(2)
    end if

    ! Collective: every rank reads the scene and gets its slab of the particles. The
    ! communicator goes by its integer handle.
    call houle_create_mpi(scene_path, MPI_COMM_WORLD%MPI_VAL, sim, status=st)
    if (any_rank(failed(st, 'houle_create_mpi'))) call quit(1)
    ! Not collective: each rank looks these up itself (the same everywhere).
    st = HOULE_OK
    if (end_time < 0) call houle_end_time(sim, end_time, status=st)
    bad = failed(st, 'houle_end_time')
    call houle_probe_index(sim, 'p1', i_p1, status=st)
    bad = failed(st, 'houle_probe_index(p1)') .or. bad
    call houle_probe_index(sim, 'front', i_front, status=st)
    bad = failed(st, 'houle_probe_index(front)') .or. bad
    if (any_rank(bad)) call quit(1)
    call print_ranks('start')

    ios = 0
    if (rank == 0) then
        open (newunit=unit, file=trim(csv_path), status='replace', action='write', iostat=ios)
        if (ios /= 0) write (error_unit, '(a)') 'mpi_dam_break_f: cannot write '//trim(csv_path)
    end if
    if (any_rank(ios /= 0)) call quit(1)
    if (rank == 0) then
        write (unit, '(a)') 'time,p1,front'
        write (*, '(a10, a15, a11)') 't (s)', 'p1 (Pa)', 'front (m)'
    end if

    rc = 0
    samples = 0
    k = 0
    do
        target = real(k, c_double)*interval
        if (target > end_time*(1 + 1.0e-12_c_double)) exit
        ! houle_advance and the probes are collective: every rank makes every call, in the
        ! same order, whatever happened before.
        mine = -huge(1.0_c_double)
        call houle_advance(sim, target, status=st)
        bad = failed(st, 'houle_advance')
        call houle_time(sim, mine(1), status=st)
        bad = failed(st, 'houle_time') .or. bad
        call houle_probe_by_index(sim, i_p1, mine(2), status=st)
        bad = failed(st, 'houle_probe_by_index(p1)') .or. bad
        call houle_probe_by_index(sim, i_front, mine(3), status=st)
        bad = failed(st, 'houle_probe_by_index(front)') .or. bad
        ! every rank's values must be rank 0's, bit for bit
        root = mine
        call MPI_Bcast(root, 3, MPI_DOUBLE_PRECISION, 0, MPI_COMM_WORLD)
        differ = any(transfer(mine, 0_c_int64_t, 3) /= transfer(root, 0_c_int64_t, 3))
        if (differ) write (error_unit, '(a, i0, a, 3es25.16e3, a, 3es25.16e3)') &
            'mpi_dam_break_f (rank ', rank, '): (t, p1, front) =', mine, ' but rank 0 has', root
        if (any_rank(bad .or. differ)) then
            rc = 1
            exit
        end if
        samples = samples + 1
        if (rank == 0) then
            write (*, '(f10.4, f15.3, f11.5)') mine
            ! 17 significant digits: the CSV round-trips every double exactly
            write (unit, '(a)') num(mine(1))//','//num(mine(2))//','//num(mine(3))
        end if
        k = k + 1
    end do
    if (rank == 0) close (unit)
    if (rc /= 0) call quit(1)

    call print_ranks('end')
    if (rank == 0) then
        call houle_step_count(sim, steps)
        write (arg, '(f12.4)') end_time
        write (error_unit, '(a, i0, a, i0, a, i0, a)') 'mpi_dam_break_f: ', steps, &
            ' steps to t = '//trim(adjustl(arg))//' s on ', nranks, &
            ' ranks; probe values equal on every rank at all ', samples, &
            ' samples; wrote '//trim(csv_path)
    end if
    call quit(0)

contains

    !> Prints a failed status with houle's message; whether it failed.
    logical function failed(status, what)
        integer, intent(in) :: status
        character(len=*), intent(in) :: what
        failed = status /= HOULE_OK
        if (failed) write (error_unit, '(a, i0, a)') 'mpi_dam_break_f (rank ', rank, '): '// &
            what//': '//houle_status_name(status)//': '//houle_last_error_message()
    end function failed

    !> True on every rank when `flag` is true on some rank: the ranks stop together.
    logical function any_rank(flag)
        logical, intent(in) :: flag
        call MPI_Allreduce(flag, any_rank, 1, MPI_LOGICAL, MPI_LOR, MPI_COMM_WORLD)
    end function any_rank

    !> Rank 0 prints every rank's particle count and slab (houle_get_slab).
    subroutine print_ranks(when)
        character(len=*), intent(in) :: when
        integer(c_int64_t) :: n
        integer(c_int64_t), allocatable :: counts(:)
        real(c_double) :: slab(2)
        real(c_double), allocatable :: slabs(:, :)
        integer :: r
        call houle_particle_count(sim, n, status=st)
        bad = failed(st, 'houle_particle_count')
        call houle_get_slab(sim, slab(1), slab(2), status=st)
        bad = failed(st, 'houle_get_slab') .or. bad
        if (any_rank(bad)) call quit(1)
        allocate (counts(0:nranks - 1), slabs(2, 0:nranks - 1))
        call MPI_Gather(n, 1, MPI_INTEGER8, counts, 1, MPI_INTEGER8, 0, MPI_COMM_WORLD)
        call MPI_Gather(slab, 2, MPI_DOUBLE_PRECISION, slabs, 2, MPI_DOUBLE_PRECISION, 0, &
            MPI_COMM_WORLD)
        if (rank == 0) then
            do r = 0, nranks - 1
                write (*, '(a, i0, a, i6, a, g0.6, a, g0.6, a)') when//': rank ', r, ': ', &
                    counts(r), ' particles, slab [', slabs(1, r), ', ', slabs(2, r), ') m'
            end do
            write (*, '(a, i0, a, i0, a)') when//': ', sum(counts), ' particles on ', &
                nranks, ' ranks'
        end if
    end subroutine print_ranks

    !> Destroys the simulation (collective; before MPI_Finalize), finalises MPI and stops
    !> with `code`.
    subroutine quit(code)
        integer, intent(in) :: code
        call houle_destroy(sim)
        call MPI_Finalize()
        if (code /= 0) stop code
        stop
    end subroutine quit

    !> `x` with 17 significant digits (round-trips exactly), without blanks.
    function num(x) result(s)
        real(c_double), intent(in) :: x
        character(len=:), allocatable :: s
        character(len=32) :: buf
        write (buf, '(es24.16e3)') x
        s = trim(adjustl(buf))
    end function num
end program mpi_dam_break
