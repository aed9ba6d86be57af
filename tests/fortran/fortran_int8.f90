!> This program built with -fdefault-integer-8 (default integer and logical of 8 bytes) against module `ssdrag`
!> as installed (built with default flags), as a code whose build sets it for everything would: the module's
!> arguments are integer(c_int) and logical(ssdrag_lk), so status variables, counts and flags declared so fit
!> them. Checks its results itself (error stop).
program fortran_int8
  use, intrinsic :: iso_c_binding, only: c_double, c_int
  use ssdrag
  implicit none
  type(ssdrag_mixture) :: mix
  type(ssdrag_model_t) :: model
  real(c_double) :: K, Kn(3), as(3), ab(3), slip(3), delta(3)
  integer(c_int) :: ierr, n_clamped, n_uncovered
  integer :: wide  ! the default integer of this build
  logical(ssdrag_lk) :: covered, clamped_n(3)
  real(c_double) :: omega_n(3)
  character(len=:), allocatable :: message

  call check(bit_size(wide) == 64, 'not built with -fdefault-integer-8')
  mix%d_s = 5.0e-4_c_double
  mix%d_b = 2.5e-3_c_double
  mix%rho_s = 2500.0_c_double
  mix%rho_b = 2500.0_c_double
  mix%restitution = 0.95_c_double
  mix%friction = 0.15_c_double
  call ssdrag_model_default(model, ierr)
  call check(ierr == SSDRAG_OK, 'model_default')
  call ssdrag_model_set_policy(model, SSDRAG_POLICY_CLAMP, ierr)
  call check(ierr == SSDRAG_OK, 'set_policy clamp')
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 3.0e-3_c_double, K, ierr)
  call check(ierr == SSDRAG_OK .and. K > 0.0_c_double, 'corrected')

  ! cells 1 and 2 at Delta* = 1, r = 5; the third, 1 m wide, far above the validity box's Delta* (clamped, not
  ! covered)
  as = 0.16_c_double
  ab = 0.05_c_double
  slip = 0.5_c_double
  delta = [3.0e-3_c_double, 3.0e-3_c_double, 1.0_c_double]
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, n_clamped, ierr)
  call check(ierr == SSDRAG_OK .and. n_clamped == 1_c_int .and. Kn(1) == K, 'corrected_n')
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, n_clamped, ierr, omega_n, clamped_n)
  call check(ierr == SSDRAG_OK .and. all(clamped_n .eqv. [.false., .false., .true.]) .and. Kn(1) == K .and. &
             omega_n(1) == omega_n(2) .and. omega_n(1) /= omega_n(3), 'corrected_n fields')
  call ssdrag_omega_covered(model, 1.0_c_double, 5.0_c_double, 0.16_c_double, covered, ierr)
  call check(ierr == SSDRAG_OK, 'omega_covered')
  call ssdrag_covered_n(model, mix, as, ab, slip, delta, n_uncovered=n_uncovered, ierr=ierr)
  call check(ierr == SSDRAG_OK .and. n_uncovered == merge(1_c_int, 3_c_int, covered), 'covered_n')
  call ssdrag_corrected_n(model, mix, as, ab(1:2), slip, delta, Kn, ierr=ierr)
  message = ssdrag_last_error()
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT .and. index(message, 'size(alpha_b) = 2') > 0, 'size mismatch')

  call ssdrag_model_set_policy(model, SSDRAG_POLICY_STRICT, ierr)
  call check(ierr == SSDRAG_OK, 'set_policy strict')
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 1.0_c_double, K, ierr)
  call check(ierr == SSDRAG_ERR_OUT_OF_VALIDITY, 'strict out of validity')
  message = ssdrag_strerror(ierr)
  call check(len(message) > 0, 'strerror')
  call ssdrag_model_free(model)
  write (*, '(a,1x,a)') 'fortran_int8: ok; out of validity:', message

contains

  subroutine check(ok, what)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: what
    if (.not. ok) then
      write (*, '(a,1x,a)') 'MISMATCH', what
      error stop 1
    end if
  end subroutine

end program fortran_int8
