!> A downstream Fortran program built against the installed houle::houle_fortran.
program consumer_f
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_double
    use houle
    implicit none
    type(c_ptr) :: sim = c_null_ptr
    real(c_double) :: t, front
    character(len=1), parameter :: nl = new_line('a')
    call houle_create_from_toml('dim = 2'//nl//'end_time = 0.1'//nl//'[fluid]'//nl// &
        'gravity = [0.0, -9.81]'//nl//'reference_depth = 0.2'//nl//'[numerics]'//nl// &
        'dx = 0.02'//nl//'[tank]'//nl//'min = [0.0, 0.0]'//nl//'max = [1.0, 0.5]'//nl// &
        'walls = ["left", "right", "bottom"]'//nl//'[[fluid_box]]'//nl// &
        'min = [0.0, 0.0]'//nl//'max = [0.2, 0.2]'//nl// &
        '[[probe]]'//nl//'name = "front"'//nl//'kind = "front"'//nl, sim)
    call houle_advance(sim, 0.05_c_double)
    call houle_time(sim, t)
    call houle_probe(sim, 'front', front)
    print '(a, a, a, f6.3, a, f7.4, a)', 'consumer_f: houle ', houle_version(), ', t = ', t, &
        ' s, front = ', front, ' m'
    call houle_destroy(sim)
    if (.not. (front > 0.2_c_double)) error stop 1
end program consumer_f
