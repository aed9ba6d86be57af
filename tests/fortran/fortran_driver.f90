!> Calls the ssdrag Fortran module as an MFiX-style code would and prints `key value` lines
!> (17 significant digits, so values round-trip exactly). Argument 1: a model file without a coverage,
!> argument 2: one with a coverage (or argument 1 `--size-mismatch-without-ierr`: a call that must stop). The coverage results it knows by construction it also checks itself
!> (error stop on a mismatch).
program fortran_driver
  use, intrinsic :: iso_c_binding, only: c_double
  use ssdrag
  implicit none
  type(ssdrag_mixture) :: mix
  type(ssdrag_model_t) :: model, default_model, cov_model, no_model, cov_model_dense
  real(c_double) :: g0, K, omega
  real(c_double) :: as(5), ab(5), slip(5), delta(5), Kn(5), omega_n(5)
  logical :: clamped_n(5)
  character(len=512) :: path, cov_path
  integer :: ierr, rdf, i, n_clamped, n_uncovered
  logical :: clamped, has, covered
  ! coverage points (Delta*, r, alpha_s) and cells of the model with a coverage (written by tests/fortran/test_fortran_matches_cpp.cpp)
  real(c_double), parameter :: cov_pt(3, 6) = reshape([ &
      1.5_c_double, 10.0_c_double, 0.1_c_double, &   ! inside the coverage
      1.5_c_double, 10.0_c_double, 0.16_c_double, &  ! in the box, above the coverage's alpha_s
      2.0_c_double, 15.0_c_double, 0.2_c_double, &   ! a node's corner (bounds included)
      3.0_c_double, 14.0_c_double, 0.1_c_double, &   ! r above the interpolated range
      4.0_c_double, 12.0_c_double, 0.25_c_double, &  ! the last node's corner
      4.5_c_double, 10.0_c_double, 0.1_c_double], [3, 6])  ! outside the box
  logical, parameter :: cov_pt_expected(6) = [.true., .false., .true., .false., .true., .false.]
  real(c_double) :: cas(8), cab(8), cslip(8), cdelta(8)
  real(c_double), allocatable :: nodes(:), amin(:), amax(:), rmin(:), rmax(:)
  logical :: cov_flags(8)
  character(len=:), allocatable :: message, form_name
  real(c_double) :: box_delta_star(2), box_ratio(2), box_alpha_s(2)
  logical, parameter :: cov_flags_expected(8) = [.true., .false., .true., .false., .true., .false., .true., .true.]

  call get_command_argument(1, path)
  call get_command_argument(2, cov_path)
  mix%d_s = 5.0e-4_c_double
  mix%d_b = 5.0e-3_c_double
  mix%rho_s = 2500.0_c_double
  mix%rho_b = 900.0_c_double
  mix%restitution = 0.9_c_double
  mix%friction = 0.2_c_double
  if (trim(path) == '--size-mismatch-without-ierr') then
    ! no ierr: the program stops with the message (the test reads it from stderr)
    call ssdrag_model_default(default_model)
    as = 0.1_c_double
    call ssdrag_corrected_n(default_model, mix, as, as(1:2), as, as, Kn)
    write (*, '(a)') 'not stopped'
    stop
  end if

  do rdf = 0, 2
    mix%rdf = rdf
    call ssdrag_g0(mix, 0.16_c_double, 0.05_c_double, g0)
    call ssdrag_syamlal(mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, K)
    write (*, '(a,i0,1x,es26.17e3)') 'g0_', rdf, g0
    write (*, '(a,i0,1x,es26.17e3)') 'K_', rdf, K
  end do
  mix%rdf = SSDRAG_RDF_LEBOWITZ

  call ssdrag_model_load(trim(path), model, ierr)
  write (*, '(a,1x,i0)') 'load_status', ierr
  ! the model's form and validity box (the test's model: power_plateau on [1, 4] x [5, 15] x [0.02, 0.3])
  call ssdrag_model_form(model, form_name)
  write (*, '(a,1x,a)') 'model_form', form_name
  call check(form_name == 'power_plateau', 'model_form')
  call ssdrag_model_validity(model, box_delta_star, box_ratio, box_alpha_s)
  write (*, '(a,6(1x,es26.17e3))') 'validity', box_delta_star, box_ratio, box_alpha_s
  call check(all(box_delta_star == [1.0_c_double, 4.0_c_double]) .and. all(box_ratio == [5.0_c_double, 15.0_c_double]) &
             .and. all(box_alpha_s == [0.02_c_double, 0.3_c_double]), 'validity')
  call ssdrag_model_form(no_model, form_name, ierr)  ! a handle never loaded
  write (*, '(a,1x,i0,1x,a)') 'model_form_error', ierr, ssdrag_last_error()
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT .and. form_name == '', 'model_form error')
  call ssdrag_model_validity(no_model, box_delta_star, box_ratio, box_alpha_s, ierr)
  write (*, '(a,1x,i0,1x,a)') 'validity_error', ierr, ssdrag_last_error()
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT, 'validity error')
  call ssdrag_omega(model, 2.0_c_double, 10.0_c_double, 0.5_c_double, omega, clamped)
  write (*, '(a,1x,es26.17e3)') 'omega', omega
  write (*, '(a,1x,l1)') 'omega_clamped', clamped
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 0.011_c_double, K)
  write (*, '(a,1x,es26.17e3)') 'corrected', K
  ! the scalar call tells a clamp too (Delta* = 0.011/0.0055 = 2: inside; 0.1/0.0055 = 18.2: above the box)
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 0.011_c_double, K, clamped=clamped)
  call check(.not. clamped, 'corrected inside the box')
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 0.1_c_double, K, ierr, clamped)
  write (*, '(a,1x,es26.17e3)') 'corrected_clamped', K
  call check(ierr == SSDRAG_OK .and. clamped, 'corrected above the box')

  as = [0.0_c_double, 0.05_c_double, 0.1_c_double, 0.2_c_double, 0.01_c_double]
  ab = [0.1_c_double, 0.1_c_double, 0.05_c_double, 0.2_c_double, 0.3_c_double]
  slip = [0.5_c_double, 0.5_c_double, 0.2_c_double, 0.0_c_double, 1.0_c_double]
  delta = [5.5e-3_c_double, 1.1e-2_c_double, 2.0e-2_c_double, 5.5e-3_c_double, 2.0e-3_c_double]
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, n_clamped)
  do i = 1, 5
    write (*, '(a,i0,1x,es26.17e3)') 'corrected_n_', i - 1, Kn(i)
  end do
  write (*, '(a,1x,i0)') 'n_clamped', n_clamped
  ! the per-cell fields (omega applied, clamp flags) beside the same K, by keyword after the positional ones
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, omega=omega_n, clamped=clamped_n)
  do i = 1, 5
    write (*, '(a,i0,1x,es26.17e3)') 'fields_K_', i - 1, Kn(i)
    write (*, '(a,i0,1x,es26.17e3)') 'fields_omega_', i - 1, omega_n(i)
    write (*, '(a,i0,1x,l1)') 'fields_clamped_', i - 1, clamped_n(i)
  end do
  call check(count(clamped_n) == n_clamped, 'corrected_n clamped flags count n_clamped')
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, ierr=ierr, clamped=clamped_n(1:4))
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_clamped', ierr, ssdrag_last_error()
  call check(.not. any(clamped_n(1:4)), 'clamped after a size mismatch: all .false.')
  clamped_n = .true.
  call ssdrag_corrected_n(model, mix, [0.1_c_double, -0.1_c_double], ab(1:2), slip(1:2), delta(1:2), Kn(1:2), &
                          ierr=ierr, clamped=clamped_n(1:2))
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT .and. .not. any(clamped_n(1:2)), 'clamped after a bad cell: all .false.')
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, ierr=ierr, omega=omega_n(1:3))
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_omega', ierr, ssdrag_last_error()
  call ssdrag_syamlal_n(mix, as, ab, slip, Kn)
  do i = 1, 5
    write (*, '(a,i0,1x,es26.17e3)') 'syamlal_n_', i - 1, Kn(i)
  end do

  ! error paths: a status in ierr, the message from ssdrag_last_error
  call ssdrag_syamlal(mix, 0.6_c_double, 0.5_c_double, 0.5_c_double, K, ierr)
  write (*, '(a,1x,i0)') 'error_status', ierr
  write (*, '(a,1x,a)') 'error_message', ssdrag_last_error()
  ! arrays of different sizes: the module's own check, with a message of its own (not the one above)
  call ssdrag_corrected_n(model, mix, as, ab(1:3), slip, delta, Kn, ierr=ierr)
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_corrected_n', ierr, ssdrag_last_error()
  call ssdrag_syamlal_n(mix, as, ab, slip, Kn(1:4), ierr)
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_syamlal_n', ierr, ssdrag_last_error()
  call ssdrag_model_set_policy(model, SSDRAG_POLICY_STRICT)
  call ssdrag_omega(model, 9.0_c_double, 10.0_c_double, 0.1_c_double, omega, ierr=ierr)
  write (*, '(a,1x,i0)') 'strict_status', ierr
  ! a model without a coverage covers its box; the (strict) policy does not apply
  call ssdrag_model_has_coverage(model, has)
  write (*, '(a,1x,l1)') 'nocov_has', has
  call check(.not. has, 'nocov_has')
  call ssdrag_omega_covered(model, 2.0_c_double, 10.0_c_double, 0.1_c_double, covered)
  write (*, '(a,1x,l1)') 'nocov_in_box', covered
  call check(covered, 'nocov_in_box')
  call ssdrag_omega_covered(model, 9.0_c_double, 10.0_c_double, 0.1_c_double, covered, ierr)
  write (*, '(a,1x,i0,1x,l1)') 'nocov_out_of_box', ierr, covered
  call check(ierr == SSDRAG_OK .and. .not. covered, 'nocov_out_of_box')
  call ssdrag_model_load('/no/such/file.toml', default_model, ierr)
  write (*, '(a,1x,i0)') 'missing_file_status', ierr

  ! built-in models by name: 'dense' is in its box at alpha_s = 0.4; an unknown name is refused
  call ssdrag_model_builtin('dense', cov_model_dense, ierr)
  call check(ierr == SSDRAG_OK, 'builtin dense')
  call ssdrag_omega(cov_model_dense, 2.0_c_double, 10.0_c_double, 0.4_c_double, omega, clamped)
  write (*, '(a,1x,es26.17e3)') 'dense_omega', omega
  call check(.not. clamped, 'dense not clamped at alpha_s 0.4')
  call ssdrag_model_free(cov_model_dense)
  call ssdrag_model_builtin('sand', cov_model_dense, ierr)
  write (*, '(a,1x,i0,1x,a)') 'builtin_unknown', ierr, ssdrag_last_error()
  call check(ierr == SSDRAG_ERR_UNKNOWN_NAME, 'builtin unknown name')

  call ssdrag_model_default(default_model)
  call ssdrag_omega(default_model, 2.0_c_double, 10.0_c_double, 0.1_c_double, omega)
  write (*, '(a,1x,es26.17e3)') 'default_omega', omega
  call ssdrag_model_has_coverage(default_model, has)
  write (*, '(a,1x,l1)') 'default_has_coverage', has
  call ssdrag_omega_covered(default_model, 1.0_c_double, 5.0_c_double, 0.1_c_double, covered)
  write (*, '(a,1x,l1)') 'default_covered_1', covered
  call ssdrag_omega_covered(default_model, 2.0_c_double, 10.0_c_double, 0.3_c_double, covered)
  write (*, '(a,1x,l1)') 'default_covered_2', covered
  call check(.not. covered, 'default_covered_2')  ! alpha_s = 0.3 lies outside the default box
  call ssdrag_omega_covered(default_model, 2.0_c_double, 10.0_c_double, 0.1_c_double, covered)
  write (*, '(a,1x,l1)') 'default_covered_3', covered
  call check(covered, 'default_covered_3')  ! in the middle of the default model's data
  call ssdrag_model_free(default_model)
  call ssdrag_model_free(model)

  ! a model with a hand-made coverage
  call ssdrag_model_load(trim(cov_path), cov_model)
  call ssdrag_model_has_coverage(cov_model, has)
  write (*, '(a,1x,l1)') 'cov_has', has
  call check(has, 'cov_has')
  call ssdrag_model_coverage(cov_model, nodes, amin, amax, rmin, rmax)
  write (*, '(a,1x,i0)') 'cov_nodes', size(nodes)
  write (*, '(a,1x,es24.16)') 'cov_node_last', nodes(size(nodes))
  write (*, '(a,1x,es24.16)') 'cov_rmin_last', rmin(size(rmin))
  call check(size(nodes) == 3 .and. nodes(3) == 4.0_c_double .and. rmin(3) == 8.0_c_double .and. &
             amax(2) == 0.2_c_double, 'cov_nodes')
  do i = 1, 6
    call ssdrag_omega_covered(cov_model, cov_pt(1, i), cov_pt(2, i), cov_pt(3, i), covered)
    write (*, '(a,i0,1x,l1)') 'cov_point_', i - 1, covered
    call check(covered .eqv. cov_pt_expected(i), 'cov_point')
  end do
  ! cells at Delta* = delta / (d_s + d_b) = 1.5, 1.5, 3, 3, -, 5, -, 3.5 (r = 10); cells 5 and 7 have K = 0
  cas = [0.1_c_double, 0.16_c_double, 0.1_c_double, 0.05_c_double, 0.16_c_double, 0.1_c_double, 0.0_c_double, &
         0.2_c_double]
  cab = 0.1_c_double
  cslip = [0.5_c_double, 0.5_c_double, 0.5_c_double, 0.5_c_double, 0.0_c_double, 0.5_c_double, 0.5_c_double, &
           0.5_c_double]
  cdelta = 5.5e-3_c_double * [1.5_c_double, 1.5_c_double, 3.0_c_double, 3.0_c_double, 3.0_c_double, &
                              5.0_c_double, 3.0_c_double, 3.5_c_double]
  call ssdrag_covered_n(cov_model, mix, cas, cab, cslip, cdelta, cov_flags, n_uncovered)
  do i = 1, 8
    write (*, '(a,i0,1x,l1)') 'covered_n_', i - 1, cov_flags(i)
  end do
  write (*, '(a,1x,i0)') 'n_uncovered', n_uncovered
  call check(all(cov_flags .eqv. cov_flags_expected), 'covered_n')
  call check(n_uncovered == count(.not. cov_flags_expected), 'n_uncovered')
  n_uncovered = -1
  call ssdrag_covered_n(cov_model, mix, cas, cab, cslip, cdelta, n_uncovered=n_uncovered)
  write (*, '(a,1x,i0)') 'n_uncovered_only', n_uncovered
  call check(n_uncovered == count(.not. cov_flags_expected), 'n_uncovered_only')
  call ssdrag_covered_n(cov_model, mix, cas, cab, cslip, cdelta, ierr=ierr)
  call check(ierr == SSDRAG_OK, 'covered_n without outputs')
  cas(4) = -0.1_c_double
  call ssdrag_covered_n(cov_model, mix, cas, cab, cslip, cdelta, cov_flags, ierr=ierr)
  write (*, '(a,1x,i0)') 'covered_n_error_status', ierr
  message = ssdrag_last_error()
  write (*, '(a,1x,a)') 'covered_n_error_message', message
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT, 'covered_n error status')
  call check(index(message, 'cell 3:') > 0, 'covered_n error message')
  call ssdrag_covered_n(cov_model, mix, cas(1:3), cab, cslip, cdelta, ierr=ierr)
  call check(ierr == SSDRAG_ERR_INVALID_ARGUMENT, 'covered_n size mismatch')
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_covered_n', ierr, ssdrag_last_error()
  call ssdrag_covered_n(cov_model, mix, cas, cab, cslip, cdelta, cov_flags(1:7), ierr=ierr)
  write (*, '(a,1x,i0,1x,a)') 'size_mismatch_covered', ierr, ssdrag_last_error()
  call ssdrag_model_free(cov_model)
  write (*, '(a,1x,a)') 'version', ssdrag_version()
contains

  subroutine check(ok, what)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: what
    if (.not. ok) then
      write (*, '(a,1x,a)') 'MISMATCH', what
      error stop 1
    end if
  end subroutine

end program fortran_driver
