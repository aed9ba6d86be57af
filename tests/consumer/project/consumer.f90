program consumer_fortran
  use, intrinsic :: iso_c_binding, only: c_double
  use ssdrag
  implicit none
  type(ssdrag_mixture) :: mix
  type(ssdrag_model_t) :: model
  real(c_double) :: K, K_sb, omega
  mix%d_s = 5.0e-4_c_double
  mix%d_b = 2.5e-3_c_double
  mix%rho_s = 2500.0_c_double
  mix%rho_b = 2500.0_c_double
  mix%restitution = 0.95_c_double
  mix%friction = 0.15_c_double
  call ssdrag_model_default(model)
  call ssdrag_corrected(model, mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, 3.0e-3_c_double, K)
  ! the cell is d_s + d_b wide: Delta* = 1, r = 5
  call ssdrag_omega(model, 1.0_c_double, 5.0_c_double, 0.16_c_double, omega)
  call ssdrag_syamlal(mix, 0.16_c_double, 0.05_c_double, 0.5_c_double, K_sb)
  call ssdrag_model_free(model)
  print '(a,es20.12,a,es14.6)', 'consumer_fortran: K_cg = ', K, ', omega = ', omega
  if (abs(K_sb - 18186.4446388702_c_double) > 1.0e-6_c_double) error stop 1  ! hand value (test_syamlal.cpp)
  if (.not. omega > 0.0_c_double .or. abs(K - omega * K_sb) > 1.0e-12_c_double * K) error stop 2
end program consumer_fortran
