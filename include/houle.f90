!> houle.f90: the Fortran interface of houle, a weakly-compressible SPH solver for coastal
!> engineering. Written by hand over include/houle.h (tests/header.rs checks that every C
!> function and status is bound here, and tests/fortran/test_api.f90 calls every public
!> procedure). Fortran 2018 (gfortran >= 9), iso_c_binding.
!>
!> Conventions:
!> - a simulation is a type(c_ptr) handle: create it with houle_create or
!>   houle_create_from_toml (serial), or houle_create_mpi or houle_create_mpi_from_toml
!>   (decomposed over the ranks of an MPI communicator), release it with houle_destroy
!>   (which nullifies it);
!> - every procedure that can fail takes an optional last argument `status` (default
!>   integer). When present it receives HOULE_OK (0) or the failure's status, and the
!>   caller reads houle_last_error_message(). When absent, a failure stops the program
!>   (error stop) with the status name and the message;
!> - outputs are changed only on success (they are intent(inout));
!> - string arguments are character(len=*); trailing blanks are stripped;
!> - probe indices are 1-BASED here (1 = the scene's first [[probe]]), unlike the C API;
!>   particle ids (houle_get_ids) are identifiers, not indices: 0-based, as in the C API;
!> - kinds: particle counts, particle ids and step counts are integer(c_int64_t);
!>   dimensions, probe counts and probe indices are integer(c_int32_t); reals are
!>   real(c_double); MPI communicators are default integers (an integer communicator of
!>   `use mpi`, or comm%MPI_VAL of `use mpi_f08`);
!> - units are SI: s, m, m/s, kg/m^3, Pa;
!> - field arrays (positions, velocities) can be rank 1, dim values per particle
!>   interleaved, or rank 2 with shape (dim, n); the array must hold at least
!>   dim * particle_count values (a larger one keeps its extra values);
!> - "collective" (see houle.h): on a simulation made by houle_create_mpi*, every rank of
!>   its communicator must make that call, in the same order, from the thread that
!>   initialised MPI (a rank that skips it leaves the others waiting); on a serial
!>   simulation nothing is collective. Arguments are checked on each rank: pass valid ones
!>   everywhere. On an MPI simulation, particle counts and fields are this rank's
!>   particles; probe values are the same on every rank.
module houle
    use, intrinsic :: iso_c_binding, only: c_ptr, c_null_ptr, c_char, c_null_char, &
        c_int32_t, c_int64_t, c_double, c_size_t, c_associated, c_f_pointer
    implicit none
    private

    !> Status codes: the values of houle_status in houle.h.
    enum, bind(c)
        enumerator :: HOULE_OK = 0
        enumerator :: HOULE_ERR_NULL_ARGUMENT = 1
        enumerator :: HOULE_ERR_INVALID_ARGUMENT = 2
        enumerator :: HOULE_ERR_SCENE = 3
        enumerator :: HOULE_ERR_IO = 4
        enumerator :: HOULE_ERR_UNSTABLE = 5
        enumerator :: HOULE_ERR_MPI = 6
        enumerator :: HOULE_ERR_PANIC = 7
        enumerator :: HOULE_ERR_BUFFER_TOO_SHORT = 8
        enumerator :: HOULE_ERR_NOT_FOUND = 9
    end enum

    public :: HOULE_OK, HOULE_ERR_NULL_ARGUMENT, HOULE_ERR_INVALID_ARGUMENT, &
        HOULE_ERR_SCENE, HOULE_ERR_IO, HOULE_ERR_UNSTABLE, HOULE_ERR_MPI, HOULE_ERR_PANIC, &
        HOULE_ERR_BUFFER_TOO_SHORT, HOULE_ERR_NOT_FOUND
    public :: houle_version, houle_status_name, houle_last_error_message
    public :: houle_create, houle_create_from_toml, houle_create_mpi, &
        houle_create_mpi_from_toml, houle_destroy
    public :: houle_set_slab, houle_get_slab
    public :: houle_step, houle_step_limited, houle_advance
    public :: houle_time, houle_dt, houle_end_time, houle_step_count, houle_has_failed
    public :: houle_dim, houle_particle_count
    public :: houle_get_positions, houle_get_velocities, houle_get_densities, &
        houle_get_ids, houle_get_pressures, houle_get_vorticity
    public :: houle_probe_count, houle_probe_index, houle_probe_name, houle_probe, &
        houle_probe_by_index, houle_get_probe_values
    public :: houle_warning_count, houle_warning_message
    public :: houle_save, houle_load, houle_load_mpi, houle_set_velocities
    public :: houle_set_positions
    public :: houle_set_wavemaker, houle_get_wavemaker, houle_reflection
    public :: houle_plate_force
    public :: houle_plate_force_parts

    !> Positions (m) into a rank-1 array (interleaved) or a (dim, n) array.
    interface houle_get_positions
        module procedure get_positions_1d, get_positions_2d
    end interface houle_get_positions

    !> Velocities (m/s) into a rank-1 array (interleaved) or a (dim, n) array.
    interface houle_get_velocities
        module procedure get_velocities_1d, get_velocities_2d
    end interface houle_get_velocities

    ! The C functions, one interface each (private: call the wrappers below).
    interface
        function c_houle_version() bind(C, name="houle_version") result(p)
            import :: c_ptr
            type(c_ptr) :: p
        end function c_houle_version

        function c_houle_status_name(status) bind(C, name="houle_status_name") result(p)
            import :: c_ptr, c_int32_t
            integer(c_int32_t), value :: status
            type(c_ptr) :: p
        end function c_houle_status_name

        function c_houle_last_error_message() bind(C, name="houle_last_error_message") result(p)
            import :: c_ptr
            type(c_ptr) :: p
        end function c_houle_last_error_message

        function c_houle_create(scene_path, out) bind(C, name="houle_create") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: scene_path(*)
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_create

        function c_houle_create_from_toml(scene_toml, out) &
            bind(C, name="houle_create_from_toml") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: scene_toml(*)
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_create_from_toml

        function c_houle_save(sim, path) bind(C, name="houle_save") result(s)
            import :: c_ptr, c_char, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: path(*)
            integer(c_int32_t) :: s
        end function c_houle_save

        function c_houle_load(path, out) bind(C, name="houle_load") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: path(*)
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_load

        function c_houle_load_mpi(path, comm, out) bind(C, name="houle_load_mpi") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: path(*)
            integer(c_int32_t), value :: comm
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_load_mpi

        function c_houle_create_mpi(scene_path, comm, out) &
            bind(C, name="houle_create_mpi") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: scene_path(*)
            integer(c_int32_t), value :: comm
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_create_mpi

        function c_houle_create_mpi_from_toml(scene_toml, comm, out) &
            bind(C, name="houle_create_mpi_from_toml") result(s)
            import :: c_ptr, c_char, c_int32_t
            character(kind=c_char), intent(in) :: scene_toml(*)
            integer(c_int32_t), value :: comm
            type(c_ptr), intent(inout) :: out
            integer(c_int32_t) :: s
        end function c_houle_create_mpi_from_toml

        function c_houle_set_slab(sim, x_lo, x_hi) bind(C, name="houle_set_slab") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), value :: x_lo, x_hi
            integer(c_int32_t) :: s
        end function c_houle_set_slab

        function c_houle_set_wavemaker(sim, displacement, velocity) &
            bind(C, name="houle_set_wavemaker") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), value :: displacement, velocity
            integer(c_int32_t) :: s
        end function c_houle_set_wavemaker

        function c_houle_get_wavemaker(sim, displacement, velocity) &
            bind(C, name="houle_get_wavemaker") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: displacement, velocity
            integer(c_int32_t) :: s
        end function c_houle_get_wavemaker

        function c_houle_reflection(sim, name, kr, h_incident, h_reflected) &
            bind(C, name="houle_reflection") result(s)
            import :: c_ptr, c_char, c_double, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: name(*)
            real(c_double), intent(inout) :: kr, h_incident, h_reflected
            integer(c_int32_t) :: s
        end function c_houle_reflection

        function c_houle_plate_force(sim, name, force, moment) &
            bind(C, name="houle_plate_force") result(s)
            import :: c_ptr, c_char, c_double, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: name(*)
            real(c_double), intent(inout) :: force(3), moment
            integer(c_int32_t) :: s
        end function c_houle_plate_force

        function c_houle_plate_force_parts(sim, name, pressure, viscous) &
            bind(C, name="houle_plate_force_parts") result(s)
            import :: c_ptr, c_char, c_double, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: name(*)
            real(c_double), intent(inout) :: pressure(3), viscous(3)
            integer(c_int32_t) :: s
        end function c_houle_plate_force_parts

        function c_houle_get_slab(sim, x_lo, x_hi) bind(C, name="houle_get_slab") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: x_lo, x_hi
            integer(c_int32_t) :: s
        end function c_houle_get_slab

        subroutine c_houle_destroy(sim) bind(C, name="houle_destroy")
            import :: c_ptr
            type(c_ptr), value :: sim
        end subroutine c_houle_destroy

        function c_houle_step(sim, dt_taken) bind(C, name="houle_step") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: dt_taken
            integer(c_int32_t) :: s
        end function c_houle_step

        function c_houle_step_limited(sim, dt_max, dt_taken) &
            bind(C, name="houle_step_limited") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), value :: dt_max
            real(c_double), intent(inout) :: dt_taken
            integer(c_int32_t) :: s
        end function c_houle_step_limited

        function c_houle_advance(sim, t_end) bind(C, name="houle_advance") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), value :: t_end
            integer(c_int32_t) :: s
        end function c_houle_advance

        function c_houle_time(sim, t) bind(C, name="houle_time") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: t
            integer(c_int32_t) :: s
        end function c_houle_time

        function c_houle_dt(sim, dt) bind(C, name="houle_dt") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: dt
            integer(c_int32_t) :: s
        end function c_houle_dt

        function c_houle_end_time(sim, t_end) bind(C, name="houle_end_time") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: t_end
            integer(c_int32_t) :: s
        end function c_houle_end_time

        function c_houle_step_count(sim, steps) bind(C, name="houle_step_count") result(s)
            import :: c_ptr, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int64_t), intent(inout) :: steps
            integer(c_int32_t) :: s
        end function c_houle_step_count

        function c_houle_has_failed(sim, failed) bind(C, name="houle_has_failed") result(s)
            import :: c_ptr, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int32_t), intent(inout) :: failed
            integer(c_int32_t) :: s
        end function c_houle_has_failed

        function c_houle_dim(sim, dim) bind(C, name="houle_dim") result(s)
            import :: c_ptr, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int32_t), intent(inout) :: dim
            integer(c_int32_t) :: s
        end function c_houle_dim

        function c_houle_particle_count(sim, n) bind(C, name="houle_particle_count") result(s)
            import :: c_ptr, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int64_t), intent(inout) :: n
            integer(c_int32_t) :: s
        end function c_houle_particle_count

        function c_houle_get_positions(sim, xy, len) bind(C, name="houle_get_positions") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: xy(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_positions

        function c_houle_get_velocities(sim, uv, len) &
            bind(C, name="houle_get_velocities") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: uv(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_velocities

        function c_houle_set_velocities(sim, uv, len) &
            bind(C, name="houle_set_velocities") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(in) :: uv(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_set_velocities

        function c_houle_set_positions(sim, x, len) &
            bind(C, name="houle_set_positions") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(in) :: x(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_set_positions

        function c_houle_get_densities(sim, rho, len) bind(C, name="houle_get_densities") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: rho(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_densities

        function c_houle_get_ids(sim, ids, len) bind(C, name="houle_get_ids") result(s)
            import :: c_ptr, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int64_t), intent(inout) :: ids(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_ids

        function c_houle_get_pressures(sim, p, len) bind(C, name="houle_get_pressures") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: p(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_pressures

        function c_houle_get_vorticity(sim, w, len) bind(C, name="houle_get_vorticity") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: w(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_vorticity

        function c_houle_probe_count(sim, n) bind(C, name="houle_probe_count") result(s)
            import :: c_ptr, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int32_t), intent(inout) :: n
            integer(c_int32_t) :: s
        end function c_houle_probe_count

        function c_houle_probe_index(sim, name, index) bind(C, name="houle_probe_index") result(s)
            import :: c_ptr, c_char, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: name(*)
            integer(c_int32_t), intent(inout) :: index
            integer(c_int32_t) :: s
        end function c_houle_probe_index

        function c_houle_probe_name(sim, index, name, len) bind(C, name="houle_probe_name") result(s)
            import :: c_ptr, c_char, c_int32_t, c_int64_t
            type(c_ptr), value :: sim
            integer(c_int32_t), value :: index
            character(kind=c_char), intent(inout) :: name(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_probe_name

        function c_houle_warning_count(sim, n) bind(C, name="houle_warning_count") result(s)
            import :: c_ptr, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int32_t), intent(inout) :: n
            integer(c_int32_t) :: s
        end function c_houle_warning_count

        function c_houle_warning_message(sim, index, buf, len) &
            bind(C, name="houle_warning_message") result(s)
            import :: c_ptr, c_char, c_int32_t, c_int64_t
            type(c_ptr), value :: sim
            integer(c_int32_t), value :: index
            character(kind=c_char), intent(inout) :: buf(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_warning_message

        function c_houle_probe(sim, name, value) bind(C, name="houle_probe") result(s)
            import :: c_ptr, c_char, c_double, c_int32_t
            type(c_ptr), value :: sim
            character(kind=c_char), intent(in) :: name(*)
            real(c_double), intent(inout) :: value
            integer(c_int32_t) :: s
        end function c_houle_probe

        function c_houle_probe_by_index(sim, index, value) &
            bind(C, name="houle_probe_by_index") result(s)
            import :: c_ptr, c_double, c_int32_t
            type(c_ptr), value :: sim
            integer(c_int32_t), value :: index
            real(c_double), intent(inout) :: value
            integer(c_int32_t) :: s
        end function c_houle_probe_by_index

        function c_houle_get_probe_values(sim, values, len) &
            bind(C, name="houle_get_probe_values") result(s)
            import :: c_ptr, c_double, c_int64_t, c_int32_t
            type(c_ptr), value :: sim
            real(c_double), intent(inout) :: values(*)
            integer(c_int64_t), value :: len
            integer(c_int32_t) :: s
        end function c_houle_get_probe_values

        ! from the C library, to read the strings houle returns
        function c_strlen(s) bind(C, name="strlen") result(n)
            import :: c_ptr, c_size_t
            type(c_ptr), value :: s
            integer(c_size_t) :: n
        end function c_strlen
    end interface

contains

    ! ---- helpers --------------------------------------------------------------------------

    !> A copy of a NUL-terminated C string owned by houle.
    function from_c(p) result(s)
        type(c_ptr), intent(in) :: p
        character(len=:), allocatable :: s
        character(kind=c_char), pointer :: chars(:)
        integer :: i, n
        if (.not. c_associated(p)) then
            s = ''
            return
        end if
        n = int(c_strlen(p))
        call c_f_pointer(p, chars, [n])
        allocate (character(len=n) :: s)
        do i = 1, n
            s(i:i) = chars(i)
        end do
    end function from_c

    !> `s` without its trailing blanks, NUL-terminated, for C.
    pure function to_c(s) result(c)
        character(len=*), intent(in) :: s
        character(kind=c_char, len=:), allocatable :: c
        c = trim(s)//c_null_char
    end function to_c

    !> The NUL-terminated string in `buf` as an allocatable Fortran string.
    subroutine from_c_buffer(buf, s)
        character(kind=c_char), intent(in) :: buf(:)
        character(len=:), allocatable, intent(inout) :: s
        integer :: i, n
        n = 0
        do while (n < size(buf))
            if (buf(n + 1) == c_null_char) exit
            n = n + 1
        end do
        if (allocated(s)) deallocate (s)
        allocate (character(len=n) :: s)
        do i = 1, n
            s(i:i) = buf(i)
        end do
    end subroutine from_c_buffer

    !> Hands `st` to the caller through `status`, or stops on a failure when it is absent.
    subroutine finish(st, status)
        integer(c_int32_t), intent(in) :: st
        integer, intent(out), optional :: status
        character(len=:), allocatable :: message
        if (present(status)) then
            status = int(st)
        else if (st /= HOULE_OK) then
            message = "houle: "//houle_status_name(int(st))//": "//houle_last_error_message()
            error stop message
        end if
    end subroutine finish

    ! ---- strings ----------------------------------------------------------------------------

    !> The library's version, "MAJOR.MINOR.PATCH".
    function houle_version() result(v)
        character(len=:), allocatable :: v
        v = from_c(c_houle_version())
    end function houle_version

    !> The name of a status ("HOULE_OK", "HOULE_ERR_SCENE", ...; "HOULE_UNKNOWN_STATUS"
    !> for other values).
    function houle_status_name(status) result(name)
        integer, intent(in) :: status
        character(len=:), allocatable :: name
        name = from_c(c_houle_status_name(int(status, c_int32_t)))
    end function houle_status_name

    !> The message of the last failed call on this thread ("" if none), naming the C
    !> function and the problem. Successful calls leave it unchanged.
    function houle_last_error_message() result(message)
        character(len=:), allocatable :: message
        message = from_c(c_houle_last_error_message())
    end function houle_last_error_message

    ! ---- life cycle -------------------------------------------------------------------------

    !> Creates a simulation from the scene file `scene_path` (TOML). On success `sim` is a
    !> new handle, to be released with houle_destroy. Not collective (serial); see
    !> houle_create_mpi.
    subroutine houle_create(scene_path, sim, status)
        character(len=*), intent(in) :: scene_path
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_create(to_c(scene_path), sim), status)
    end subroutine houle_create

    !> Creates a simulation from the text of a scene (lines separated by new_line('a')).
    !> Not collective (serial); see houle_create_mpi_from_toml.
    subroutine houle_create_from_toml(scene_toml, sim, status)
        character(len=*), intent(in) :: scene_toml
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_create_from_toml(to_c(scene_toml), sim), status)
    end subroutine houle_create_from_toml

    !> Creates a simulation decomposed into slabs along x over the ranks of the MPI
    !> communicator `comm` (an integer communicator, or comm%MPI_VAL with mpi_f08), from
    !> the scene file `scene_path`, which every rank reads itself. The host must have
    !> initialised MPI with MPI_Init_thread at MPI_THREAD_FUNNELED or higher; houle
    !> duplicates the communicator. Results are bitwise those of a serial run.
    !> HOULE_ERR_MPI on every rank when MPI is not initialised, the thread level is too
    !> low, comm is MPI_COMM_NULL, the scene could not be read on another rank (that rank
    !> gets HOULE_ERR_IO or HOULE_ERR_SCENE), or the library was built without MPI.
    !> Collective over comm.
    subroutine houle_create_mpi(scene_path, comm, sim, status)
        character(len=*), intent(in) :: scene_path
        integer, intent(in) :: comm
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_create_mpi(to_c(scene_path), int(comm, c_int32_t), sim), status)
    end subroutine houle_create_mpi

    !> Creates an MPI simulation from the text of a scene (the same on every rank);
    !> everything else as for houle_create_mpi. Collective over comm.
    subroutine houle_create_mpi_from_toml(scene_toml, comm, sim, status)
        character(len=*), intent(in) :: scene_toml
        integer, intent(in) :: comm
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_create_mpi_from_toml(to_c(scene_toml), int(comm, c_int32_t), sim), &
            status)
    end subroutine houle_create_mpi_from_toml

    !> Writes a checkpoint of `sim` to the file `path` (atomically; a simulation loaded
    !> from it continues bit for bit). Collective on an MPI simulation.
    subroutine houle_save(sim, path, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: path
        integer, intent(out), optional :: status
        call finish(c_houle_save(sim, to_c(path)), status)
    end subroutine houle_save

    !> Creates a (serial) simulation from the checkpoint file `path`. Not collective.
    subroutine houle_load(path, sim, status)
        character(len=*), intent(in) :: path
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_load(to_c(path), sim), status)
    end subroutine houle_load

    !> Creates a simulation from the checkpoint file `path`, decomposed over the ranks of
    !> `comm` (any number of ranks, whatever wrote it). Collective over comm.
    subroutine houle_load_mpi(path, comm, sim, status)
        character(len=*), intent(in) :: path
        integer, intent(in) :: comm
        type(c_ptr), intent(inout) :: sim
        integer, intent(out), optional :: status
        call finish(c_houle_load_mpi(to_c(path), int(comm, c_int32_t), sim), status)
    end subroutine houle_load_mpi

    !> Releases a simulation and sets `sim` to c_null_ptr; a null handle is a no-op.
    !> Collective on an MPI simulation (destroy before MPI_Finalize).
    subroutine houle_destroy(sim)
        type(c_ptr), intent(inout) :: sim
        call c_houle_destroy(sim)
        sim = c_null_ptr
    end subroutine houle_destroy

    ! ---- time stepping ----------------------------------------------------------------------

    !> One adaptive step; `dt_taken` (s) receives the step taken. Collective on an MPI simulation.
    subroutine houle_step(sim, dt_taken, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), optional :: dt_taken
        integer, intent(out), optional :: status
        real(c_double) :: dt
        integer(c_int32_t) :: st
        st = c_houle_step(sim, dt)
        if (st == HOULE_OK .and. present(dt_taken)) dt_taken = dt
        call finish(st, status)
    end subroutine houle_step

    !> One adaptive step of at most `dt_max` (s, > 0). Collective on an MPI simulation.
    subroutine houle_step_limited(sim, dt_max, dt_taken, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in) :: dt_max
        real(c_double), intent(inout), optional :: dt_taken
        integer, intent(out), optional :: status
        real(c_double) :: dt
        integer(c_int32_t) :: st
        st = c_houle_step_limited(sim, dt_max, dt)
        if (st == HOULE_OK .and. present(dt_taken)) dt_taken = dt
        call finish(st, status)
    end subroutine houle_step_limited

    !> Steps until the time `t_end` (s), landing on it exactly. Collective on an MPI simulation.
    subroutine houle_advance(sim, t_end, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in) :: t_end
        integer, intent(out), optional :: status
        call finish(c_houle_advance(sim, t_end), status)
    end subroutine houle_advance

    ! ---- MPI decomposition ------------------------------------------------------------------

    !> Imposes this rank's slab [x_lo, x_hi) along x (m). In rank order the slabs must tile
    !> the tank: rank r's x_hi equals rank r+1's x_lo, x_lo < x_hi, rank 0's x_lo is at or
    !> below the tank's minimum x and the last rank's x_hi at or above its maximum; else
    !> HOULE_ERR_INVALID_ARGUMENT on every rank. Particles move to their new owners at
    !> once; houle then keeps these bounds (no rebalancing). On a serial simulation the
    !> one slab must cover the tank. Collective on an MPI simulation.
    subroutine houle_set_slab(sim, x_lo, x_hi, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in) :: x_lo, x_hi
        integer, intent(out), optional :: status
        call finish(c_houle_set_slab(sim, x_lo, x_hi), status)
    end subroutine houle_set_slab

    !> This rank's current slab bounds (m, along x): set by houle_set_slab, else chosen by
    !> houle (they move at each rebalance). A serial simulation has one slab, the tank.
    !> Not collective.
    subroutine houle_get_slab(sim, x_lo, x_hi, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout) :: x_lo, x_hi
        integer, intent(out), optional :: status
        call finish(c_houle_get_slab(sim, x_lo, x_hi), status)
    end subroutine houle_get_slab

    ! ---- the wavemaker driven by the host ----------------------------------------------------

    !> The piston of a scene with [wavemaker] motion = "host" for the next step: at
    !> displacement (m, from rest) now, moving at velocity (m/s) through the step. Call it
    !> before each step (collective under MPI, the same values on every rank).
    subroutine houle_set_wavemaker(sim, displacement, velocity, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in) :: displacement, velocity
        integer, intent(out), optional :: status
        call finish(c_houle_set_wavemaker(sim, displacement, velocity), status)
    end subroutine houle_set_wavemaker

    !> The piston's displacement (m, from rest) and velocity (m/s) now, for any motion.
    subroutine houle_get_wavemaker(sim, displacement, velocity, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout) :: displacement, velocity
        integer, intent(out), optional :: status
        call finish(c_houle_get_wavemaker(sim, displacement, velocity), status)
    end subroutine houle_get_wavemaker

    !> The in-run analysis `name` ([[analysis]] kind = "reflection") from its samples so far:
    !> the reflection coefficient and the incident and reflected wave heights (m).
    subroutine houle_reflection(sim, name, kr, h_incident, h_reflected, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: name
        real(c_double), intent(inout) :: kr, h_incident, h_reflected
        integer, intent(out), optional :: status
        call finish(c_houle_reflection(sim, to_c(name), kr, h_incident, h_reflected), status)
    end subroutine houle_reflection

    !> The force (N/m: x, y and a zero third component in 2D) on the plate `name`
    !> ([[plate]]; pressure, plus the viscous stress on a no-slip plate) and its moment
    !> about the plate's centre (N m/m), now. Collective.
    subroutine houle_plate_force(sim, name, force, moment, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: name
        real(c_double), intent(inout) :: force(3), moment
        integer, intent(out), optional :: status
        call finish(c_houle_plate_force(sim, to_c(name), force, moment), status)
    end subroutine houle_plate_force

    !> The two parts of the force on the plate `name` (N/m, x, y and a zero third
    !> component in 2D): the pressure's and the viscous stress's (zero on a slip plate);
    !> their sum is houle_plate_force's. Collective.
    subroutine houle_plate_force_parts(sim, name, pressure, viscous, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: name
        real(c_double), intent(inout) :: pressure(3), viscous(3)
        integer, intent(out), optional :: status
        call finish(c_houle_plate_force_parts(sim, to_c(name), pressure, viscous), status)
    end subroutine houle_plate_force_parts

    ! ---- state ------------------------------------------------------------------------------

    !> The current physical time (s).
    subroutine houle_time(sim, t, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout) :: t
        integer, intent(out), optional :: status
        call finish(c_houle_time(sim, t), status)
    end subroutine houle_time

    !> The last step taken (s); 0 before the first step.
    subroutine houle_dt(sim, dt, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout) :: dt
        integer, intent(out), optional :: status
        call finish(c_houle_dt(sim, dt), status)
    end subroutine houle_dt

    !> The scene's end_time (s).
    subroutine houle_end_time(sim, t_end, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout) :: t_end
        integer, intent(out), optional :: status
        call finish(c_houle_end_time(sim, t_end), status)
    end subroutine houle_end_time

    !> The number of steps taken so far.
    subroutine houle_step_count(sim, steps, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int64_t), intent(inout) :: steps
        integer, intent(out), optional :: status
        call finish(c_houle_step_count(sim, steps), status)
    end subroutine houle_step_count

    !> Whether an instability stopped the simulation.
    subroutine houle_has_failed(sim, failed, status)
        type(c_ptr), intent(in) :: sim
        logical, intent(inout) :: failed
        integer, intent(out), optional :: status
        integer(c_int32_t) :: f, st
        st = c_houle_has_failed(sim, f)
        if (st == HOULE_OK) failed = f /= 0
        call finish(st, status)
    end subroutine houle_has_failed

    !> The number of space dimensions (2 or 3).
    subroutine houle_dim(sim, dim, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(inout) :: dim
        integer, intent(out), optional :: status
        call finish(c_houle_dim(sim, dim), status)
    end subroutine houle_dim

    !> The number of fluid particles (this rank's, on an MPI simulation; it can change
    !> at each step as particles migrate).
    subroutine houle_particle_count(sim, n, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int64_t), intent(inout) :: n
        integer, intent(out), optional :: status
        call finish(c_houle_particle_count(sim, n), status)
    end subroutine houle_particle_count

    ! ---- particle fields --------------------------------------------------------------------

    subroutine get_positions_1d(sim, xy, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: xy(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_positions(sim, xy, size(xy, kind=c_int64_t)), status)
    end subroutine get_positions_1d

    subroutine get_positions_2d(sim, xy, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: xy(:, :)
        integer, intent(out), optional :: status
        call finish(c_houle_get_positions(sim, xy, size(xy, kind=c_int64_t)), status)
    end subroutine get_positions_2d

    !> Sets the particles' velocities (m/s) from `uv`, laid out as houle_get_velocities
    !> gives them (dim values per particle, in houle_get_ids order). Collective on an MPI
    !> simulation (each rank its own particles').
    subroutine houle_set_velocities(sim, uv, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in), contiguous :: uv(:)
        integer, intent(out), optional :: status
        call finish(c_houle_set_velocities(sim, uv, size(uv, kind=c_int64_t)), status)
    end subroutine houle_set_velocities

    !> Sets this rank's particles' positions (m) from x, laid out as houle_get_positions
    !> gives them (dim values per particle, in houle_get_ids order): inside the tank, ahead
    !> of the piston, not inside a plate. Collective on an MPI simulation (a particle placed
    !> in another rank's slab moves there: read the ids again).
    subroutine houle_set_positions(sim, x, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(in), contiguous :: x(:)
        integer, intent(out), optional :: status
        call finish(c_houle_set_positions(sim, x, size(x, kind=c_int64_t)), status)
    end subroutine houle_set_positions

    subroutine get_velocities_1d(sim, uv, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: uv(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_velocities(sim, uv, size(uv, kind=c_int64_t)), status)
    end subroutine get_velocities_1d

    subroutine get_velocities_2d(sim, uv, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: uv(:, :)
        integer, intent(out), optional :: status
        call finish(c_houle_get_velocities(sim, uv, size(uv, kind=c_int64_t)), status)
    end subroutine get_velocities_2d

    !> Densities (kg/m^3), one per particle; `rho` must hold particle_count values.
    subroutine houle_get_densities(sim, rho, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: rho(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_densities(sim, rho, size(rho, kind=c_int64_t)), status)
    end subroutine houle_get_densities

    !> Global particle ids (0-based, the same particle has the same id on any rank and for
    !> any number of ranks), one per particle in the order of the other fields; `ids` must
    !> hold particle_count values. Not collective.
    subroutine houle_get_ids(sim, ids, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int64_t), intent(inout), contiguous :: ids(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_ids(sim, ids, size(ids, kind=c_int64_t)), status)
    end subroutine houle_get_ids

    !> Pressures (Pa), one per particle; `p` must hold particle_count values.
    subroutine houle_get_pressures(sim, p, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: p(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_pressures(sim, p, size(p, kind=c_int64_t)), status)
    end subroutine houle_get_pressures

    !> The vorticity (1/s) of this rank's particles: 1 value per particle in 2D (omega_z),
    !> 3 in 3D (interleaved), in the order of houle_get_positions. Collective.
    subroutine houle_get_vorticity(sim, w, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: w(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_vorticity(sim, w, size(w, kind=c_int64_t)), status)
    end subroutine houle_get_vorticity

    ! ---- probes -----------------------------------------------------------------------------

    !> The number of probes of the scene.
    subroutine houle_probe_count(sim, n, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(inout) :: n
        integer, intent(out), optional :: status
        call finish(c_houle_probe_count(sim, n), status)
    end subroutine houle_probe_count

    !> The 1-based index of the probe called `name` (HOULE_ERR_NOT_FOUND if none).
    subroutine houle_probe_index(sim, name, index, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: name
        integer(c_int32_t), intent(inout) :: index
        integer, intent(out), optional :: status
        integer(c_int32_t) :: i, st
        st = c_houle_probe_index(sim, to_c(name), i)
        if (st == HOULE_OK) index = i + 1
        call finish(st, status)
    end subroutine houle_probe_index

    !> The name of the probe at the 1-based `index`.
    subroutine houle_probe_name(sim, index, name, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(in) :: index
        character(len=:), allocatable, intent(inout) :: name
        integer, intent(out), optional :: status
        character(kind=c_char), allocatable :: buf(:)
        integer(c_int64_t) :: room
        integer(c_int32_t) :: st
        room = 64
        do
            allocate (buf(room))
            st = c_houle_probe_name(sim, c_index(index), buf, room)
            if (st /= HOULE_ERR_BUFFER_TOO_SHORT .or. room >= 2_c_int64_t**20) exit
            deallocate (buf)
            room = room*8
        end do
        if (st == HOULE_OK) call from_c_buffer(buf, name)
        call finish(st, status)
    end subroutine houle_probe_name

    !> The number of warnings the simulation found at creation (valid but doubtful scene
    !> values; they never change the physics).
    subroutine houle_warning_count(sim, n, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(inout) :: n
        integer, intent(out), optional :: status
        call finish(c_houle_warning_count(sim, n), status)
    end subroutine houle_warning_count

    !> The warning of 1-based `index` (1 to houle_warning_count).
    subroutine houle_warning_message(sim, index, message, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(in) :: index
        character(len=:), allocatable, intent(inout) :: message
        integer, intent(out), optional :: status
        character(kind=c_char), allocatable :: buf(:)
        integer(c_int64_t) :: room
        integer(c_int32_t) :: st
        room = 256
        do
            allocate (buf(room))
            st = c_houle_warning_message(sim, c_index(index), buf, room)
            if (st /= HOULE_ERR_BUFFER_TOO_SHORT .or. room >= 2_c_int64_t**20) exit
            deallocate (buf)
            room = room*8
        end do
        if (st == HOULE_OK) call from_c_buffer(buf, message)
        call finish(st, status)
    end subroutine houle_warning_message

    !> The value of the probe called `name` at the current time (Pa for pressure probes,
    !> m for front and elevation). Collective on an MPI simulation.
    subroutine houle_probe(sim, name, value, status)
        type(c_ptr), intent(in) :: sim
        character(len=*), intent(in) :: name
        real(c_double), intent(inout) :: value
        integer, intent(out), optional :: status
        call finish(c_houle_probe(sim, to_c(name), value), status)
    end subroutine houle_probe

    !> The value of the probe at the 1-based `index` at the current time.
    !> Collective on an MPI simulation.
    subroutine houle_probe_by_index(sim, index, value, status)
        type(c_ptr), intent(in) :: sim
        integer(c_int32_t), intent(in) :: index
        real(c_double), intent(inout) :: value
        integer, intent(out), optional :: status
        call finish(c_houle_probe_by_index(sim, c_index(index), value), status)
    end subroutine houle_probe_by_index

    !> The values of all probes at the current time: values(i) is the probe of 1-based
    !> index i; `values` must hold probe_count values. Collective on an MPI simulation.
    subroutine houle_get_probe_values(sim, values, status)
        type(c_ptr), intent(in) :: sim
        real(c_double), intent(inout), contiguous :: values(:)
        integer, intent(out), optional :: status
        call finish(c_houle_get_probe_values(sim, values, size(values, kind=c_int64_t)), status)
    end subroutine houle_get_probe_values

    !> The C (0-based) index of a Fortran (1-based) one; -1 for any index below 1.
    pure function c_index(index) result(i)
        integer(c_int32_t), intent(in) :: index
        integer(c_int32_t) :: i
        if (index >= 1) then
            i = index - 1
        else
            i = -1
        end if
    end function c_index

end module houle
