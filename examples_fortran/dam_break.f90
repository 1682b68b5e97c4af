!> dam_break_f: a Fortran host that owns the time loop.
!>
!>   dam_break_f SCENE.toml OUT.csv [INTERVAL [END_TIME]]
!>
!> The Fortran twin of examples_c/dam_break.c: every INTERVAL seconds (default 0.01 s)
!> until END_TIME (default: the scene's end_time), advance to that time, read the wall
!> pressure (probe "p1", Pa) and the surge front (probe "front", m), print them and write
!> them to OUT.csv (header `time,p1,front`). Sampling times are k * INTERVAL, as in the
!> runner `houle run`.
program dam_break
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_double, c_int32_t, c_int64_t
    use, intrinsic :: iso_fortran_env, only: error_unit
    use houle
    implicit none

    type(c_ptr) :: sim = c_null_ptr
    character(len=4096) :: scene_path, csv_path, arg
    real(c_double) :: interval, end_time, target, t, p1, front
    integer(c_int32_t) :: i_p1, i_front
    integer(c_int64_t) :: k, steps
    integer :: nargs, ios, unit, st

    nargs = command_argument_count()
    if (nargs < 2 .or. nargs > 4) then
        write (error_unit, '(a)') 'usage: dam_break_f SCENE.toml OUT.csv [INTERVAL [END_TIME]]'
        stop 2
    end if
    call get_command_argument(1, scene_path)
    call get_command_argument(2, csv_path)
    interval = 0.01_c_double
    end_time = -1
    if (nargs >= 3) then
        call get_command_argument(3, arg)
        read (arg, *, iostat=ios) interval
        if (ios /= 0 .or. .not. (interval > 0)) then
            write (error_unit, '(a)') 'dam_break_f: INTERVAL = '//trim(arg)//': not a positive number'
            stop 2
        end if
    end if
    if (nargs >= 4) then
        call get_command_argument(4, arg)
        read (arg, *, iostat=ios) end_time
        if (ios /= 0 .or. .not. (end_time > 0)) then
            write (error_unit, '(a)') 'dam_break_f: END_TIME = '//trim(arg)//': not a positive number'
            stop 2
        end if
    end if

    ! With the status argument the host handles the failure itself ...
    call houle_create(scene_path, sim, status=st)
    if (st /= HOULE_OK) then
        write (error_unit, '(a)') 'dam_break_f: '//houle_status_name(st)//': '// &
            houle_last_error_message()
        stop 1
    end if
    ! ... without it, a failure stops the program with houle's message.
    if (end_time < 0) call houle_end_time(sim, end_time)
    call houle_probe_index(sim, 'p1', i_p1)
    call houle_probe_index(sim, 'front', i_front)

    open (newunit=unit, file=trim(csv_path), status='replace', action='write', iostat=ios)
    if (ios /= 0) then
        write (error_unit, '(a)') 'dam_break_f: cannot write '//trim(csv_path)
        call houle_destroy(sim)
        stop 1
    end if
    write (unit, '(a)') 'time,p1,front'
    write (*, '(a10, a15, a11)') 't (s)', 'p1 (Pa)', 'front (m)'

    k = 0
    do
        target = real(k, c_double)*interval
        if (target > end_time*(1 + 1.0e-12_c_double)) exit
        call houle_advance(sim, target, status=st)
        if (st /= HOULE_OK) then
            write (error_unit, '(a)') 'dam_break_f: '//houle_last_error_message()
            close (unit)
            call houle_destroy(sim)
            stop 1
        end if
        call houle_time(sim, t)
        call houle_probe_by_index(sim, i_p1, p1)
        call houle_probe_by_index(sim, i_front, front)
        write (*, '(f10.4, f15.3, f11.5)') t, p1, front
        ! 17 significant digits: the CSV round-trips every double exactly
        write (unit, '(a)') num(t)//','//num(p1)//','//num(front)
        k = k + 1
    end do
    close (unit)

    call houle_step_count(sim, steps)
    write (arg, '(f12.4)') end_time
    write (error_unit, '(a, i0, a)') 'dam_break_f: ', steps, ' steps to t = '// &
        trim(adjustl(arg))//' s; wrote '//trim(csv_path)
    call houle_destroy(sim)

contains

    !> `x` with 17 significant digits (round-trips exactly), without blanks.
    function num(x) result(s)
        real(c_double), intent(in) :: x
        character(len=:), allocatable :: s
        character(len=32) :: buf
        write (buf, '(es24.16e3)') x
        s = trim(adjustl(buf))
    end function num
end program dam_break
