!> test_error_stop_f: without the optional status argument, a failure stops the program
!> (error stop) with the status name and houle's message. ctest expects the output
!> "houle: HOULE_ERR_IO: houle_create: I/O error: cannot read scene file /nonexistent/..."
!> and a non-zero exit.
program test_error_stop
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr
    use houle
    implicit none
    type(c_ptr) :: sim = c_null_ptr
    call houle_create('/nonexistent/scene.toml', sim)
    print '(a)', 'FAIL: houle_create returned instead of stopping'
    call houle_destroy(sim)
end program test_error_stop
