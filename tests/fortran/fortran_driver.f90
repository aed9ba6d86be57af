!> Calls the ssdrag Fortran module as an MFiX-style code would and prints `key value` lines
!> (17 significant digits, so values round-trip exactly). Argument 1: a model file.
program fortran_driver
  use, intrinsic :: iso_c_binding, only: c_double
  use ssdrag
  implicit none
  type(ssdrag_mixture) :: mix
  type(ssdrag_model_t) :: model, default_model
  real(c_double) :: g0, K, omega
  real(c_double) :: as(5), ab(5), slip(5), delta(5), Kn(5)
  character(len=512) :: path
  integer :: ierr, rdf, i, n_clamped
  logical :: clamped

  call get_command_argument(1, path)
  mix%d_s = 5.0e-4_c_double
  mix%d_b = 5.0e-3_c_double
  mix%rho_s = 2500.0_c_double
  mix%rho_b = 900.0_c_double
  mix%restitution = 0.9_c_double
  mix%friction = 0.2_c_double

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
  call ssdrag_omega(model, 2.0_c_double, 10.0_c_double, 0.5_c_double, omega, clamped)
  write (*, '(a,1x,es26.17e3)') 'omega', omega
  write (*, '(a,1x,l1)') 'omega_clamped', clamped
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 0.011_c_double, K)
  write (*, '(a,1x,es26.17e3)') 'corrected', K

  as = [0.0_c_double, 0.05_c_double, 0.1_c_double, 0.2_c_double, 0.01_c_double]
  ab = [0.1_c_double, 0.1_c_double, 0.05_c_double, 0.2_c_double, 0.3_c_double]
  slip = [0.5_c_double, 0.5_c_double, 0.2_c_double, 0.0_c_double, 1.0_c_double]
  delta = [5.5e-3_c_double, 1.1e-2_c_double, 2.0e-2_c_double, 5.5e-3_c_double, 2.0e-3_c_double]
  call ssdrag_corrected_n(model, mix, as, ab, slip, delta, Kn, n_clamped)
  do i = 1, 5
    write (*, '(a,i0,1x,es26.17e3)') 'corrected_n_', i - 1, Kn(i)
  end do
  write (*, '(a,1x,i0)') 'n_clamped', n_clamped
  call ssdrag_syamlal_n(mix, as, ab, slip, Kn)
  do i = 1, 5
    write (*, '(a,i0,1x,es26.17e3)') 'syamlal_n_', i - 1, Kn(i)
  end do

  ! error paths: a status in ierr, the message from ssdrag_last_error
  call ssdrag_syamlal(mix, 0.6_c_double, 0.5_c_double, 0.5_c_double, K, ierr)
  write (*, '(a,1x,i0)') 'error_status', ierr
  write (*, '(a,1x,a)') 'error_message', ssdrag_last_error()
  call ssdrag_model_set_policy(model, SSDRAG_POLICY_STRICT)
  call ssdrag_omega(model, 9.0_c_double, 10.0_c_double, 0.1_c_double, omega, ierr=ierr)
  write (*, '(a,1x,i0)') 'strict_status', ierr
  call ssdrag_model_load('/no/such/file.toml', default_model, ierr)
  write (*, '(a,1x,i0)') 'missing_file_status', ierr

  call ssdrag_model_default(default_model)
  call ssdrag_omega(default_model, 2.0_c_double, 10.0_c_double, 0.1_c_double, omega)
  write (*, '(a,1x,es26.17e3)') 'default_omega', omega
  call ssdrag_model_free(default_model)
  call ssdrag_model_free(model)
  write (*, '(a,1x,a)') 'version', ssdrag_version()
end program fortran_driver
