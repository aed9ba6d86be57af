// A library holding one kernel helper out of line, a form's functor (a template, whose demangled name has its
// arguments between the class and ::operator()): kernels_inlined.sh must refuse it (closure.kernels_inlined_fixture).
namespace ssdrag::detail {

template <bool Exponential>
struct PlateauOmega {
  [[gnu::noinline]] double operator()(double D, double alpha_s) const { return Exponential ? D * alpha_s : D; }
};
template struct PlateauOmega<true>;

}  // namespace ssdrag::detail
