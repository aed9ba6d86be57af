!> Fortran 2008 interface to the ssdrag closure library (corrected Syamlal solid-solid drag).
!>
!> Thin wrappers over the C API (ssdrag.h). Every wrapper takes an optional `ierr`: when present it receives
!> the status (SSDRAG_OK = 0 on success) and the caller handles errors; when absent, a failure stops the
!> program with the library's message (error stop). ssdrag_last_error() returns the message of the
!> calling thread's last failure (the module's own checks included: arrays of different sizes); a successful
!> call leaves it unchanged. SI units throughout: diameters and delta [m], densities [kg/m^3],
!> slip = |u_b - u_s| [m/s], K [kg m^-3 s^-1].
!>
!> Integer arguments (ierr, policy, status, n_clamped, n_uncovered) are integer(c_int), whatever the compiler
!> flags of this module or of its caller: a plain `integer` where the default integer is c_int (gfortran's
!> default), `integer(c_int)` in code compiled with -fdefault-integer-8 and the like. Logical arguments
!> (clamped, has, covered) are logical(ssdrag_lk), 4-byte logicals likewise: a plain `logical` under gfortran's
!> default flags, `logical(ssdrag_lk)` in code compiled with -fdefault-integer-8.
module ssdrag
  use, intrinsic :: iso_c_binding, only: c_double, c_int, c_size_t, c_ptr, c_char, c_null_ptr, c_null_char, &
                                         c_associated, c_f_pointer, c_loc
  use, intrinsic :: iso_fortran_env, only: error_unit
  implicit none
  private

  public :: ssdrag_mixture, ssdrag_model_t
  public :: ssdrag_model_default, ssdrag_model_load, ssdrag_model_builtin, ssdrag_model_free, ssdrag_model_set_policy
  public :: ssdrag_model_form, ssdrag_model_validity
  public :: ssdrag_g0, ssdrag_syamlal, ssdrag_omega, ssdrag_corrected
  public :: ssdrag_syamlal_n, ssdrag_corrected_n
  public :: ssdrag_model_has_coverage, ssdrag_model_coverage, ssdrag_omega_covered, ssdrag_covered_n
  public :: ssdrag_last_error, ssdrag_strerror, ssdrag_version

  !> The kind of the module's logical arguments (4 bytes: gfortran's default logical), whatever the flags.
  integer, parameter, public :: ssdrag_lk = 4
  integer(c_int), parameter, public :: SSDRAG_OK = 0
  integer(c_int), parameter, public :: SSDRAG_ERR_INVALID_ARGUMENT = 1
  integer(c_int), parameter, public :: SSDRAG_ERR_OUT_OF_VALIDITY = 2
  integer(c_int), parameter, public :: SSDRAG_ERR_MODEL_FILE = 3
  integer(c_int), parameter, public :: SSDRAG_ERR_UNKNOWN_NAME = 4
  integer(c_int), parameter, public :: SSDRAG_ERR_INTERNAL = 5
  integer(c_int), parameter, public :: SSDRAG_RDF_LEBOWITZ = 0
  integer(c_int), parameter, public :: SSDRAG_RDF_MANSOORI = 1
  integer(c_int), parameter, public :: SSDRAG_RDF_CARNAHAN_STARLING = 2
  integer(c_int), parameter, public :: SSDRAG_POLICY_CLAMP = 0
  integer(c_int), parameter, public :: SSDRAG_POLICY_STRICT = 1

  !> Mirrors struct ssdrag_mixture. A default-initialised value plus the six numbers is valid.
  type, bind(c) :: ssdrag_mixture
    real(c_double) :: d_s = 0.0_c_double, d_b = 0.0_c_double          !< diameters [m]
    real(c_double) :: rho_s = 0.0_c_double, rho_b = 0.0_c_double      !< densities [kg/m^3]
    real(c_double) :: restitution = 0.0_c_double                      !< e in [0, 1]
    real(c_double) :: friction = 0.0_c_double                         !< mu_f >= 0
    integer(c_int) :: rdf = SSDRAG_RDF_LEBOWITZ                       !< g0 form
    real(c_double) :: max_packing = 0.0_c_double                      !< 0 selects the default 0.64
  end type ssdrag_mixture

  !> A correction model handle; free it with ssdrag_model_free.
  type :: ssdrag_model_t
    type(c_ptr) :: ptr = c_null_ptr
  end type ssdrag_model_t

  interface
    ! intent(inout), not out: the C side writes these only on success, and the value the wrapper sets before
    ! the call must survive a failure (an intent(out) actual argument is undefined on entry).
    integer(c_int) function c_model_default(out) bind(c, name="ssdrag_model_default")
      import :: c_int, c_ptr
      type(c_ptr), intent(inout) :: out
    end function
    integer(c_int) function c_model_load(path, out) bind(c, name="ssdrag_model_load")
      import :: c_int, c_ptr, c_char
      character(kind=c_char), intent(in) :: path(*)
      type(c_ptr), intent(inout) :: out
    end function
    integer(c_int) function c_model_builtin(name, out) bind(c, name="ssdrag_model_builtin")
      import :: c_int, c_ptr, c_char
      character(kind=c_char), intent(in) :: name(*)
      type(c_ptr), intent(inout) :: out
    end function
    subroutine c_model_free(model) bind(c, name="ssdrag_model_free")
      import :: c_ptr
      type(c_ptr), value :: model
    end subroutine
    integer(c_int) function c_model_set_policy(model, policy) bind(c, name="ssdrag_model_set_policy")
      import :: c_int, c_ptr
      type(c_ptr), value :: model
      integer(c_int), value :: policy
    end function
    integer(c_int) function c_model_form(model, name) bind(c, name="ssdrag_model_form")
      import :: c_int, c_ptr
      type(c_ptr), value :: model
      type(c_ptr), intent(inout) :: name  ! const char**: a static string
    end function
    integer(c_int) function c_model_validity(model, box) bind(c, name="ssdrag_model_validity")
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: model
      real(c_double), intent(inout) :: box(6)
    end function
    type(c_ptr) function c_last_error() bind(c, name="ssdrag_last_error")
      import :: c_ptr
    end function
    ! Not in ssdrag.h: makes `message` this thread's last error (the module's own checks); returns `status`.
    integer(c_int) function c_set_error(status, message) bind(c, name="ssdrag_internal_set_error")
      import :: c_int, c_char
      integer(c_int), value :: status
      character(kind=c_char), intent(in) :: message(*)
    end function
    type(c_ptr) function c_strerror(status) bind(c, name="ssdrag_strerror")
      import :: c_ptr, c_int
      integer(c_int), value :: status
    end function
    type(c_ptr) function c_version() bind(c, name="ssdrag_version")
      import :: c_ptr
    end function
    integer(c_size_t) function c_strlen(s) bind(c, name="strlen")
      import :: c_size_t, c_ptr
      type(c_ptr), value :: s
    end function
    integer(c_int) function c_g0(mix, alpha_s, alpha_b, g0) bind(c, name="ssdrag_g0")
      import :: c_int, c_double, ssdrag_mixture
      type(ssdrag_mixture), intent(in) :: mix
      real(c_double), value :: alpha_s, alpha_b
      real(c_double), intent(out) :: g0
    end function
    integer(c_int) function c_syamlal(mix, alpha_s, alpha_b, slip, K) bind(c, name="ssdrag_syamlal")
      import :: c_int, c_double, ssdrag_mixture
      type(ssdrag_mixture), intent(in) :: mix
      real(c_double), value :: alpha_s, alpha_b, slip
      real(c_double), intent(out) :: K
    end function
    integer(c_int) function c_omega_ex(model, delta_star, ratio, alpha_s, omega, clamped) &
        bind(c, name="ssdrag_omega_ex")
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: model
      real(c_double), value :: delta_star, ratio, alpha_s
      real(c_double), intent(out) :: omega
      integer(c_int), intent(out) :: clamped
    end function
    integer(c_int) function c_corrected_ex(model, mix, alpha_s, alpha_b, slip, delta, K, clamped) &
        bind(c, name="ssdrag_corrected_ex")
      import :: c_int, c_double, c_ptr, ssdrag_mixture
      type(c_ptr), value :: model
      type(ssdrag_mixture), intent(in) :: mix
      real(c_double), value :: alpha_s, alpha_b, slip, delta
      real(c_double), intent(out) :: K
      integer(c_int), intent(out) :: clamped
    end function
    integer(c_int) function c_syamlal_n(mix, n, alpha_s, alpha_b, slip, K) bind(c, name="ssdrag_syamlal_n")
      import :: c_int, c_double, c_size_t, ssdrag_mixture
      type(ssdrag_mixture), intent(in) :: mix
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: alpha_s(*), alpha_b(*), slip(*)
      real(c_double), intent(out) :: K(*)
    end function
    integer(c_int) function c_corrected_n_ex(model, mix, n, alpha_s, alpha_b, slip, delta, K, n_clamped) &
        bind(c, name="ssdrag_corrected_n_ex")
      import :: c_int, c_double, c_size_t, c_ptr, ssdrag_mixture
      type(c_ptr), value :: model
      type(ssdrag_mixture), intent(in) :: mix
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: alpha_s(*), alpha_b(*), slip(*), delta(*)
      real(c_double), intent(out) :: K(*)
      integer(c_size_t), intent(out) :: n_clamped
    end function
    integer(c_int) function c_corrected_n_fields(model, mix, n, alpha_s, alpha_b, slip, delta, K, omega, clamped, &
                                                 n_clamped) bind(c, name="ssdrag_corrected_n_fields")
      import :: c_int, c_double, c_size_t, c_ptr, ssdrag_mixture
      type(c_ptr), value :: model
      type(ssdrag_mixture), intent(in) :: mix
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: alpha_s(*), alpha_b(*), slip(*), delta(*)
      real(c_double), intent(out) :: K(*)
      type(c_ptr), value :: omega, clamped  ! double[n] / int[n] or NULL
      integer(c_size_t), intent(out) :: n_clamped
    end function
    integer(c_int) function c_model_has_coverage(model, has) bind(c, name="ssdrag_model_has_coverage")
      import :: c_int, c_ptr
      type(c_ptr), value :: model
      integer(c_int), intent(out) :: has
    end function
    integer(c_int) function c_model_coverage(model, capacity, n_nodes, delta_star, alpha_s_min, alpha_s_max, &
                                             ratio_min, ratio_max) bind(c, name="ssdrag_model_coverage")
      import :: c_int, c_size_t, c_ptr
      type(c_ptr), value :: model
      integer(c_size_t), value :: capacity
      integer(c_size_t), intent(out) :: n_nodes
      type(c_ptr), value :: delta_star, alpha_s_min, alpha_s_max, ratio_min, ratio_max  ! double[capacity] or NULL
    end function
    integer(c_int) function c_omega_covered(model, delta_star, ratio, alpha_s, covered) &
        bind(c, name="ssdrag_omega_covered")
      import :: c_int, c_double, c_ptr
      type(c_ptr), value :: model
      real(c_double), value :: delta_star, ratio, alpha_s
      integer(c_int), intent(out) :: covered
    end function
    integer(c_int) function c_covered_n(model, mix, n, alpha_s, alpha_b, slip, delta, covered, n_uncovered) &
        bind(c, name="ssdrag_covered_n")
      import :: c_int, c_double, c_size_t, c_ptr, ssdrag_mixture
      type(c_ptr), value :: model
      type(ssdrag_mixture), intent(in) :: mix
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: alpha_s(*), alpha_b(*), slip(*), delta(*)
      type(c_ptr), value :: covered  ! int[n] or NULL
      integer(c_size_t), intent(out) :: n_uncovered
    end function
  end interface

contains

  !> Copies a NUL-terminated C string into a Fortran string.
  function from_c_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer :: i, n
    if (.not. c_associated(p)) then
      s = ""
      return
    end if
    n = int(c_strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate (character(len=n) :: s)
    do i = 1, n
      s(i:i) = chars(i)
    end do
  end function

  !> A count for an integer(c_int) argument (the largest c_int if more: > 2^31 - 1 cells in one call).
  elemental function to_c_int(count) result(i)
    integer(c_size_t), intent(in) :: count
    integer(c_int) :: i
    i = int(min(count, int(huge(0_c_int), c_size_t)), c_int)
  end function

  !> Hands a status to the caller (ierr present) or stops with the library's message.
  subroutine finish(status, ierr)
    integer(c_int), intent(in) :: status
    integer(c_int), intent(out), optional :: ierr
    if (present(ierr)) then
      ierr = status
    else if (status /= SSDRAG_OK) then
      write (error_unit, '(a)') "ssdrag: " // from_c_string(c_last_error())
      error stop 1
    end if
  end subroutine

  !> Arrays of one batched call differ in size: the message (which arrays, which sizes) becomes the thread's
  !> last error, as for the library's own checks, and SSDRAG_ERR_INVALID_ARGUMENT goes to finish.
  subroutine size_mismatch(routine, names, sizes, ierr)
    character(len=*), intent(in) :: routine, names(:)
    integer(c_size_t), intent(in) :: sizes(:)
    integer(c_int), intent(out), optional :: ierr
    character(len=:), allocatable :: msg
    character(len=24) :: digits
    integer :: i
    msg = routine // ": arrays of different sizes:"
    do i = 1, size(names)
      write (digits, '(i0)') sizes(i)
      if (i > 1) msg = msg // ","
      msg = msg // " size(" // trim(names(i)) // ") = " // trim(digits)
    end do
    msg = msg // "; all must have the size of " // trim(names(1))
    call finish(c_set_error(SSDRAG_ERR_INVALID_ARGUMENT, msg // c_null_char), ierr)
  end subroutine

  !> .true. when an optional per-cell array (`name`, `m` entries) has the cells' size `n`; else the module's
  !> size-mismatch failure, naming it beside alpha_s.
  logical function fits_cells(routine, name, n, m, ierr)
    character(len=*), intent(in) :: routine, name
    integer(c_size_t), intent(in) :: n, m
    integer(c_int), intent(out), optional :: ierr
    fits_cells = m == n
    if (.not. fits_cells) call size_mismatch(routine, [character(len=7) :: "alpha_s", name], [n, m], ierr)
  end function

  function ssdrag_last_error() result(msg)
    character(len=:), allocatable :: msg
    msg = from_c_string(c_last_error())
  end function

  function ssdrag_strerror(status) result(msg)
    integer(c_int), intent(in) :: status
    character(len=:), allocatable :: msg
    msg = from_c_string(c_strerror(status))
  end function

  function ssdrag_version() result(v)
    character(len=:), allocatable :: v
    v = from_c_string(c_version())
  end function

  subroutine ssdrag_model_default(model, ierr)
    type(ssdrag_model_t), intent(out) :: model
    integer(c_int), intent(out), optional :: ierr
    call finish(c_model_default(model%ptr), ierr)
  end subroutine

  subroutine ssdrag_model_load(path, model, ierr)
    character(len=*), intent(in) :: path
    type(ssdrag_model_t), intent(out) :: model
    integer(c_int), intent(out), optional :: ierr
    call finish(c_model_load(trim(path) // c_null_char, model%ptr), ierr)
  end subroutine

  ! A model built into the library by name: 'default' or 'dense' (cells up to alpha_s = 0.47); another name is
  ! SSDRAG_ERR_UNKNOWN_NAME, its message naming the valid ones.
  subroutine ssdrag_model_builtin(name, model, ierr)
    character(len=*), intent(in) :: name
    type(ssdrag_model_t), intent(out) :: model
    integer(c_int), intent(out), optional :: ierr
    call finish(c_model_builtin(trim(name) // c_null_char, model%ptr), ierr)
  end subroutine

  subroutine ssdrag_model_free(model)
    type(ssdrag_model_t), intent(inout) :: model
    call c_model_free(model%ptr)
    model%ptr = c_null_ptr
  end subroutine

  subroutine ssdrag_model_set_policy(model, policy, ierr)
    type(ssdrag_model_t), intent(in) :: model
    integer(c_int), intent(in) :: policy
    integer(c_int), intent(out), optional :: ierr
    call finish(c_model_set_policy(model%ptr, policy), ierr)
  end subroutine

  !> The model's correction form, e.g. "exp_blend_coupled" ("" on failure).
  subroutine ssdrag_model_form(model, name, ierr)
    type(ssdrag_model_t), intent(in) :: model
    character(len=:), allocatable, intent(out) :: name
    integer(c_int), intent(out), optional :: ierr
    type(c_ptr) :: p
    integer(c_int) :: status
    p = c_null_ptr
    status = c_model_form(model%ptr, p)
    name = from_c_string(p)
    call finish(status, ierr)
  end subroutine

  !> The model's validity box, each as [lo, hi]: delta_star = Delta / (d_s + d_b) [-], ratio = d_b / d_s [-]
  !> and alpha_s [-] (0 on failure).
  subroutine ssdrag_model_validity(model, delta_star, ratio, alpha_s, ierr)
    type(ssdrag_model_t), intent(in) :: model
    real(c_double), intent(out) :: delta_star(2), ratio(2), alpha_s(2)
    integer(c_int), intent(out), optional :: ierr
    real(c_double) :: box(6)
    integer(c_int) :: status
    box = 0.0_c_double  ! the C side writes it only on success
    status = c_model_validity(model%ptr, box)
    delta_star = box(1:2)
    ratio = box(3:4)
    alpha_s = box(5:6)
    call finish(status, ierr)
  end subroutine

  !> Radial distribution function at contact g0 [-].
  subroutine ssdrag_g0(mix, alpha_s, alpha_b, g0, ierr)
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in) :: alpha_s, alpha_b
    real(c_double), intent(out) :: g0
    integer(c_int), intent(out), optional :: ierr
    call finish(c_g0(mix, alpha_s, alpha_b, g0), ierr)
  end subroutine

  !> Syamlal's K_sb [kg m^-3 s^-1] (Shah & Jalali 2020, eq. 10).
  subroutine ssdrag_syamlal(mix, alpha_s, alpha_b, slip, K, ierr)
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in) :: alpha_s, alpha_b, slip
    real(c_double), intent(out) :: K
    integer(c_int), intent(out), optional :: ierr
    call finish(c_syamlal(mix, alpha_s, alpha_b, slip, K), ierr)
  end subroutine

  !> Correction factor omega(delta_star, ratio, alpha_s); `clamped` is .true. when the point was moved
  !> into the model's validity box.
  subroutine ssdrag_omega(model, delta_star, ratio, alpha_s, omega, clamped, ierr)
    type(ssdrag_model_t), intent(in) :: model
    real(c_double), intent(in) :: delta_star, ratio, alpha_s
    real(c_double), intent(out) :: omega
    logical(ssdrag_lk), intent(out), optional :: clamped
    integer(c_int), intent(out), optional :: ierr
    integer(c_int) :: c
    c = 0  ! on failure clamped reads .false., not an unset value
    call finish(c_omega_ex(model%ptr, delta_star, ratio, alpha_s, omega, c), ierr)
    if (present(clamped)) clamped = c /= 0
  end subroutine

  !> Corrected coefficient K_cg = omega K_sb [kg m^-3 s^-1] for a cell of size delta [m]. `clamped` (after ierr,
  !> so that calls with a positional ierr stay as they were: pass it as clamped=) tells when omega's point was
  !> moved into the validity box.
  subroutine ssdrag_corrected(model, mix, alpha_s, alpha_b, slip, delta, K, ierr, clamped)
    type(ssdrag_model_t), intent(in) :: model
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in) :: alpha_s, alpha_b, slip, delta
    real(c_double), intent(out) :: K
    integer(c_int), intent(out), optional :: ierr
    logical(ssdrag_lk), intent(out), optional :: clamped
    integer(c_int) :: c
    c = 0  ! on failure clamped reads .false., not an unset value
    call finish(c_corrected_ex(model%ptr, mix, alpha_s, alpha_b, slip, delta, K, c), ierr)
    if (present(clamped)) clamped = c /= 0
  end subroutine

  !> Batched K_sb over cells; all arrays of the same size.
  subroutine ssdrag_syamlal_n(mix, alpha_s, alpha_b, slip, K, ierr)
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in), contiguous :: alpha_s(:), alpha_b(:), slip(:)
    real(c_double), intent(out), contiguous :: K(:)
    integer(c_int), intent(out), optional :: ierr
    integer(c_size_t) :: n, sizes(4)
    sizes = [size(alpha_s, kind=c_size_t), size(alpha_b, kind=c_size_t), size(slip, kind=c_size_t), &
             size(K, kind=c_size_t)]
    if (any(sizes /= sizes(1))) then
      call size_mismatch("ssdrag_syamlal_n", [character(len=7) :: "alpha_s", "alpha_b", "slip", "K"], sizes, ierr)
      return
    end if
    n = sizes(1)
    call finish(c_syamlal_n(mix, n, alpha_s, alpha_b, slip, K), ierr)
  end subroutine

  !> Batched K_cg over cells; all arrays of the same size. `n_clamped` receives the number of cells whose
  !> point was clamped into the validity box. Per-cell fields for a solver's diagnostics, each optional and of
  !> the cells' size: `omega` the factor applied, K_cg / K_sb (omega at the cell's point clamped into the
  !> validity box; 1 where K = 0), undefined on failure as K; `clamped` .true. where that point was moved into
  !> the box, all .false. on a failure (as the scalar calls' `clamped`; it takes a temporary integer array of
  !> the cells' size). K is the same with or without them.
  subroutine ssdrag_corrected_n(model, mix, alpha_s, alpha_b, slip, delta, K, n_clamped, ierr, omega, clamped)
    type(ssdrag_model_t), intent(in) :: model
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in), contiguous :: alpha_s(:), alpha_b(:), slip(:), delta(:)
    real(c_double), intent(out), contiguous :: K(:)
    integer(c_int), intent(out), optional :: n_clamped
    integer(c_int), intent(out), optional :: ierr
    real(c_double), intent(out), contiguous, target, optional :: omega(:)
    logical(ssdrag_lk), intent(out), optional :: clamped(:)
    integer(c_int), allocatable, target :: flags(:)
    type(c_ptr) :: omega_ptr, flags_ptr
    integer(c_int) :: status
    integer(c_size_t) :: n, c, sizes(5)
    if (present(clamped)) clamped = .false.  ! what any failure leaves, as in the scalar calls
    sizes = [size(alpha_s, kind=c_size_t), size(alpha_b, kind=c_size_t), size(slip, kind=c_size_t), &
             size(delta, kind=c_size_t), size(K, kind=c_size_t)]
    if (any(sizes /= sizes(1))) then
      call size_mismatch("ssdrag_corrected_n", [character(len=7) :: "alpha_s", "alpha_b", "slip", "delta", "K"], &
                         sizes, ierr)
      return
    end if
    n = sizes(1)
    if (present(omega)) then
      if (.not. fits_cells("ssdrag_corrected_n", "omega", n, size(omega, kind=c_size_t), ierr)) return
    end if
    if (present(clamped)) then
      if (.not. fits_cells("ssdrag_corrected_n", "clamped", n, size(clamped, kind=c_size_t), ierr)) return
    end if
    c = 0
    if (.not. (present(omega) .or. present(clamped))) then
      status = c_corrected_n_ex(model%ptr, mix, n, alpha_s, alpha_b, slip, delta, K, c)
    else
      omega_ptr = c_null_ptr
      flags_ptr = c_null_ptr
      if (present(omega) .and. n > 0) omega_ptr = c_loc(omega)  ! written in place, as K
      if (present(clamped)) then
        allocate (flags(max(n, 1_c_size_t)))
        flags_ptr = c_loc(flags)
      end if
      status = c_corrected_n_fields(model%ptr, mix, n, alpha_s, alpha_b, slip, delta, K, omega_ptr, flags_ptr, c)
      if (status == SSDRAG_OK .and. present(clamped)) clamped = flags(1:n) /= 0
    end if
    call finish(status, ierr)
    if (present(n_clamped)) n_clamped = to_c_int(c)
  end subroutine

  !> `has` is .true. when the model carries a coverage (where in its validity box the fit had data).
  subroutine ssdrag_model_has_coverage(model, has, ierr)
    type(ssdrag_model_t), intent(in) :: model
    logical(ssdrag_lk), intent(out) :: has
    integer(c_int), intent(out), optional :: ierr
    integer(c_int) :: h
    h = 0
    call finish(c_model_has_coverage(model%ptr, h), ierr)
    has = h /= 0
  end subroutine

  !> The coverage's nodes: per node delta_star (ascending) and the alpha_s and r range of its points, in
  !> arrays allocated here (size 0 for a model without a coverage).
  subroutine ssdrag_model_coverage(model, delta_star, alpha_s_min, alpha_s_max, ratio_min, ratio_max, ierr)
    type(ssdrag_model_t), intent(in) :: model
    real(c_double), allocatable, target, intent(out) :: delta_star(:), alpha_s_min(:), alpha_s_max(:), &
                                                        ratio_min(:), ratio_max(:)
    integer(c_int), intent(out), optional :: ierr
    integer(c_size_t) :: n, capacity
    integer(c_int) :: status
    n = 0
    status = c_model_coverage(model%ptr, 0_c_size_t, n, c_null_ptr, c_null_ptr, c_null_ptr, c_null_ptr, c_null_ptr)
    if (status == SSDRAG_OK) then
      allocate (delta_star(n), alpha_s_min(n), alpha_s_max(n), ratio_min(n), ratio_max(n))
      capacity = n  ! by value; n is the count written back (one variable for both: a gfortran warning)
      if (n > 0) status = c_model_coverage(model%ptr, capacity, n, c_loc(delta_star), c_loc(alpha_s_min), &
                                           c_loc(alpha_s_max), c_loc(ratio_min), c_loc(ratio_max))
    end if
    call finish(status, ierr)
  end subroutine

  !> `covered` is .true. when omega at (delta_star, ratio, alpha_s) rests on the model's data: inside the
  !> validity box and inside the model's coverage (a model without one covers its whole box). The validity
  !> policy does not apply.
  subroutine ssdrag_omega_covered(model, delta_star, ratio, alpha_s, covered, ierr)
    type(ssdrag_model_t), intent(in) :: model
    real(c_double), intent(in) :: delta_star, ratio, alpha_s
    logical(ssdrag_lk), intent(out) :: covered
    integer(c_int), intent(out), optional :: ierr
    integer(c_int) :: c
    c = 0
    call finish(c_omega_covered(model%ptr, delta_star, ratio, alpha_s, c), ierr)
    covered = c /= 0
  end subroutine

  !> Per cell, whether the point ssdrag_corrected_n evaluates there is covered (as ssdrag_omega_covered);
  !> cells with K = 0 (alpha_s, alpha_b or slip 0) count as covered. All arrays of the same size;
  !> `covered` (optional, logical, .false. = extrapolated) is set only on success (it takes a temporary
  !> integer array of the cells' size); `n_uncovered` receives the number of cells not covered.
  subroutine ssdrag_covered_n(model, mix, alpha_s, alpha_b, slip, delta, covered, n_uncovered, ierr)
    type(ssdrag_model_t), intent(in) :: model
    type(ssdrag_mixture), intent(in) :: mix
    real(c_double), intent(in), contiguous :: alpha_s(:), alpha_b(:), slip(:), delta(:)
    logical(ssdrag_lk), intent(out), optional :: covered(:)
    integer(c_int), intent(out), optional :: n_uncovered
    integer(c_int), intent(out), optional :: ierr
    integer(c_int), allocatable, target :: flags(:)
    integer(c_int) :: status
    integer(c_size_t) :: n, c, sizes(4)
    sizes = [size(alpha_s, kind=c_size_t), size(alpha_b, kind=c_size_t), size(slip, kind=c_size_t), &
             size(delta, kind=c_size_t)]
    if (any(sizes /= sizes(1))) then
      call size_mismatch("ssdrag_covered_n", [character(len=7) :: "alpha_s", "alpha_b", "slip", "delta"], sizes, ierr)
      return
    end if
    n = sizes(1)
    if (present(covered)) then
      if (.not. fits_cells("ssdrag_covered_n", "covered", n, size(covered, kind=c_size_t), ierr)) return
    end if
    c = 0
    if (present(covered)) then
      allocate (flags(max(n, 1_c_size_t)))
      status = c_covered_n(model%ptr, mix, n, alpha_s, alpha_b, slip, delta, c_loc(flags), c)
      if (status == SSDRAG_OK) covered = flags(1:n) /= 0
    else
      status = c_covered_n(model%ptr, mix, n, alpha_s, alpha_b, slip, delta, c_null_ptr, c)
    end if
    call finish(status, ierr)
    if (present(n_uncovered)) n_uncovered = to_c_int(c)
  end subroutine

end module ssdrag
