!> wave_channel_host_f: a Fortran host that drives the wavemaker from its own time loop.
!>
!>   wave_channel_host_f SCENE.toml OUT.csv INTERVAL END_TIME AMPLITUDE FREQUENCY [RAMP]
!>
!> The Fortran twin of examples_c/wave_channel_host.c. SCENE.toml has [wavemaker]
!> motion = "host"; before every step the host gives the paddle of motion = "regular"
!> (order 1) at the current time t:
!>   X = r a sin(w t),  U = r' a sin(w t) + r a w cos(w t),
!>   r = (1 - cos(pi t / T)) / 2 for t < T, 1 after,  r' = (pi / (2 T)) sin(pi t / T),
!> a = AMPLITUDE, w = 2 pi FREQUENCY, T = RAMP (default two periods). Every INTERVAL
!> seconds the probe values go to OUT.csv (header `time,<probe names>`), at the times
!> k * INTERVAL that the runner `houle run` samples.
program wave_channel_host
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_double, c_int32_t, c_int64_t
    use, intrinsic :: iso_fortran_env, only: error_unit
    use houle
    implicit none

    real(c_double), parameter :: pi = 3.14159265358979323846_c_double
    type(c_ptr) :: sim = c_null_ptr
    character(len=4096) :: scene_path, csv_path, arg
    character(len=:), allocatable :: name, header, line
    real(c_double) :: nums(5), interval, end_time, a, f, ramp, target, t, x, u
    real(c_double), allocatable :: values(:)
    integer(c_int32_t) :: n, i
    integer(c_int64_t) :: k
    integer :: nargs, ios, unit

    nargs = command_argument_count()
    if (nargs < 6 .or. nargs > 7) call usage()
    call get_command_argument(1, scene_path)
    call get_command_argument(2, csv_path)
    nums = 0
    do i = 3, nargs
        call get_command_argument(i, arg)
        read (arg, *, iostat=ios) nums(i - 2)
        if (ios /= 0 .or. .not. (nums(i - 2) > 0)) call usage()
    end do
    interval = nums(1)
    end_time = nums(2)
    a = nums(3)
    f = nums(4)
    ramp = 2/f
    if (nargs == 7) ramp = nums(5)

    ! without a status argument, a failure stops the program with houle's message
    call houle_create(scene_path, sim)
    call houle_probe_count(sim, n)
    allocate (values(n))
    header = 'time'
    do i = 1, n
        call houle_probe_name(sim, i, name)
        header = header//','//name
    end do
    open (newunit=unit, file=trim(csv_path), status='replace', action='write', iostat=ios)
    if (ios /= 0) then
        write (error_unit, '(a)') 'wave_channel_host_f: cannot write '//trim(csv_path)
        call houle_destroy(sim)
        stop 1
    end if
    write (unit, '(a)') header

    k = 0
    do
        target = real(k, c_double)*interval
        if (target > end_time*(1 + 1.0e-12_c_double)) exit
        call houle_time(sim, t)
        ! the host's own loop: set the paddle, one step of at most what is left
        do while (t < target .and. target - t > 1.0e-12_c_double*max(abs(target), 1.0_c_double))
            call paddle(t, x, u)
            call houle_set_wavemaker(sim, x, u)
            call houle_step_limited(sim, target - t)
            call houle_time(sim, t)
        end do
        call houle_get_probe_values(sim, values)
        line = num(t)
        do i = 1, n
            line = line//','//num(values(i))
        end do
        write (unit, '(a)') line
        k = k + 1
    end do
    close (unit)
    call houle_get_wavemaker(sim, x, u)
    write (error_unit, '(a)') 'wave_channel_host_f: paddle at '//num(x)//' m, '//num(u)//' m/s'
    call houle_destroy(sim)

contains

    subroutine usage()
        write (error_unit, '(a)') 'usage: wave_channel_host_f SCENE.toml OUT.csv INTERVAL '// &
            'END_TIME AMPLITUDE FREQUENCY [RAMP] (all numbers positive)'
        stop 2
    end subroutine usage

    !> The regular paddle of order 1 with its ramp (docs/SCENE.md, "[wavemaker]").
    subroutine paddle(t, x, u)
        real(c_double), intent(in) :: t
        real(c_double), intent(out) :: x, u
        real(c_double) :: w, r, dr, c
        w = 2*pi*f
        r = 1
        dr = 0
        if (ramp > 0 .and. t < ramp) then
            c = pi/ramp
            r = 0.5_c_double*(1 - cos(c*t))
            dr = 0.5_c_double*c*sin(c*t)
        end if
        x = r*(a*sin(w*t))
        u = dr*(a*sin(w*t)) + r*(w*(a*cos(w*t)))
    end subroutine paddle

    !> `x` with 17 significant digits (round-trips exactly), without blanks.
    function num(x) result(s)
        real(c_double), intent(in) :: x
        character(len=:), allocatable :: s
        character(len=32) :: buf
        write (buf, '(es24.16e3)') x
        s = trim(adjustl(buf))
    end function num
end program wave_channel_host
