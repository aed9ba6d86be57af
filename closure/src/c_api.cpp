// The only extern "C" code of ssdrag: converts C structs to C++ types and exceptions to status codes.
#include "ssdrag/ssdrag.h"

#include <algorithm>
#include <iterator>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "detail/corrected_fields_int.hpp"
#include "detail/uncovered_cells.hpp"
#include "ssdrag/corrected.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/model_file.hpp"
#include "ssdrag/syamlal.hpp"
#include "ssdrag/version.hpp"

struct ssdrag_model {
  ssdrag::CorrectionModel model;
};

namespace {

thread_local std::string last_error;

/// Runs `body`, mapping every exception to a status and recording its message for ssdrag_last_error().
/// A success leaves the message alone (like errno): a solver may check a batch of statuses and read it after.
template <class Body>
int guarded(Body&& body) noexcept {
  try {
    body();
    return SSDRAG_OK;
  } catch (const ssdrag::InvalidArgument& e) {
    last_error = e.what();
    return SSDRAG_ERR_INVALID_ARGUMENT;
  } catch (const ssdrag::OutOfValidity& e) {
    last_error = e.what();
    return SSDRAG_ERR_OUT_OF_VALIDITY;
  } catch (const ssdrag::ModelFileError& e) {
    last_error = e.what();
    return SSDRAG_ERR_MODEL_FILE;
  } catch (const ssdrag::UnknownName& e) {
    last_error = e.what();
    return SSDRAG_ERR_UNKNOWN_NAME;
  } catch (const std::exception& e) {
    last_error = e.what();
    return SSDRAG_ERR_INTERNAL;
  } catch (...) {
    last_error = "unknown internal error";
    return SSDRAG_ERR_INTERNAL;
  }
}

void require(const void* p, const char* name) {
  if (p == nullptr) throw ssdrag::InvalidArgument(std::string("null pointer: ") + name);
}

ssdrag::Mixture to_mixture(const ssdrag_mixture* mix) {
  require(mix, "mix");
  ssdrag::Mixture m;
  m.d_s_m = mix->d_s;
  m.d_b_m = mix->d_b;
  m.rho_s_kg_m3 = mix->rho_s;
  m.rho_b_kg_m3 = mix->rho_b;
  m.restitution = mix->restitution;
  m.friction = mix->friction;
  m.rdf = static_cast<ssdrag::RadialDistribution>(mix->rdf);
  m.max_packing = mix->max_packing == 0.0 ? ssdrag::default_max_packing : mix->max_packing;
  ssdrag::validate(m);
  return m;
}

const ssdrag::CorrectionModel& to_model(const ssdrag_model* model) {
  require(model, "model");
  return model->model;
}

}  // namespace

extern "C" {

const char* ssdrag_version(void) { return ssdrag::version_string; }

int ssdrag_model_default(ssdrag_model** out) {
  return guarded([&] {
    require(out, "out");
    *out = new ssdrag_model{ssdrag::default_model()};
  });
}

int ssdrag_model_builtin(const char* name, ssdrag_model** out) {
  return guarded([&] {
    require(name, "name");
    require(out, "out");
    *out = new ssdrag_model{ssdrag::built_in_model(name)};
  });
}

int ssdrag_model_load(const char* path, ssdrag_model** out) {
  return guarded([&] {
    require(path, "path");
    require(out, "out");
    *out = new ssdrag_model{ssdrag::load_model(path)};
  });
}

void ssdrag_model_free(ssdrag_model* model) { delete model; }

int ssdrag_model_set_policy(ssdrag_model* model, int policy) {
  return guarded([&] {
    require(model, "model");
    if (policy != SSDRAG_POLICY_CLAMP && policy != SSDRAG_POLICY_STRICT) {
      throw ssdrag::InvalidArgument("policy = " + std::to_string(policy) +
                                    "; allowed: SSDRAG_POLICY_CLAMP (0), SSDRAG_POLICY_STRICT (1)");
    }
    model->model.set_policy(policy == SSDRAG_POLICY_STRICT ? ssdrag::ValidityPolicy::strict
                                                           : ssdrag::ValidityPolicy::clamp);
  });
}

int ssdrag_model_form(const ssdrag_model* model, const char** name) {
  return guarded([&] {
    require(name, "name");
    *name = to_model(model).form().name().data();  // registry names are string literals
  });
}

int ssdrag_model_validity(const ssdrag_model* model, double box[6]) {
  return guarded([&] {
    require(box, "box");
    const ssdrag::ValidityBox& b = to_model(model).validity();
    const double v[6] = {b.delta_star[0], b.delta_star[1], b.ratio[0], b.ratio[1], b.alpha_s[0], b.alpha_s[1]};
    for (int i = 0; i < 6; ++i) box[i] = v[i];
  });
}

int ssdrag_model_has_coverage(const ssdrag_model* model, int* has) {
  return guarded([&] {
    require(has, "has");
    *has = to_model(model).coverage().has_value() ? 1 : 0;
  });
}

int ssdrag_model_coverage(const ssdrag_model* model, size_t capacity, size_t* n_nodes, double* delta_star,
                          double* alpha_s_min, double* alpha_s_max, double* ratio_min, double* ratio_max) {
  return guarded([&] {
    require(n_nodes, "n_nodes");
    const std::optional<ssdrag::Coverage>& c = to_model(model).coverage();
    const std::size_t n = c ? c->delta_star.size() : 0;
    double* const out[] = {delta_star, alpha_s_min, alpha_s_max, ratio_min, ratio_max};
    const bool none = std::all_of(std::begin(out), std::end(out), [](const double* p) { return p == nullptr; });
    if (!none) {
      if (std::any_of(std::begin(out), std::end(out), [](const double* p) { return p == nullptr; }))
        throw ssdrag::InvalidArgument("ssdrag_model_coverage: either all five arrays or none (to ask for the size)");
      if (capacity < n)
        throw ssdrag::InvalidArgument("ssdrag_model_coverage: capacity = " + std::to_string(capacity) +
                                      " entries, the coverage has " + std::to_string(n) + " nodes");
      const std::vector<double>* in[] = {&c->delta_star, &c->alpha_s_min, &c->alpha_s_max, &c->ratio_min,
                                         &c->ratio_max};
      for (int a = 0; a < 5 && n > 0; ++a) std::copy(in[a]->begin(), in[a]->end(), out[a]);
    }
    *n_nodes = n;
  });
}

const char* ssdrag_last_error(void) { return last_error.c_str(); }

// Not in ssdrag.h: for the Fortran module, whose own checks (arrays of different sizes) then report through
// ssdrag_last_error() like every other failure. Returns `status`.
int ssdrag_internal_set_error(int status, const char* message) {
  try {
    last_error = message != nullptr ? message : "";
  } catch (...) {  // out of memory: keep the status
  }
  return status;
}

const char* ssdrag_strerror(int status) {
  switch (status) {
    case SSDRAG_OK: return "success";
    case SSDRAG_ERR_INVALID_ARGUMENT: return "invalid argument";
    case SSDRAG_ERR_OUT_OF_VALIDITY: return "outside the correction model's validity box (strict mode)";
    case SSDRAG_ERR_MODEL_FILE: return "model file missing, unreadable or malformed";
    case SSDRAG_ERR_UNKNOWN_NAME: return "unknown name";
    case SSDRAG_ERR_INTERNAL: return "internal error";
    default: return "unknown status code";
  }
}

int ssdrag_g0(const ssdrag_mixture* mix, double alpha_s, double alpha_b, double* g0) {
  return guarded([&] {
    require(g0, "g0");
    *g0 = ssdrag::g0(to_mixture(mix), alpha_s, alpha_b);
  });
}

int ssdrag_syamlal(const ssdrag_mixture* mix, double alpha_s, double alpha_b, double slip, double* K) {
  return guarded([&] {
    require(K, "K");
    *K = ssdrag::syamlal_coefficient(to_mixture(mix), alpha_s, alpha_b, slip);
  });
}

int ssdrag_omega(const ssdrag_model* model, double delta_star, double ratio, double alpha_s, double* omega) {
  return ssdrag_omega_ex(model, delta_star, ratio, alpha_s, omega, nullptr);
}

int ssdrag_omega_ex(const ssdrag_model* model, double delta_star, double ratio, double alpha_s, double* omega,
                    int* clamped) {
  return guarded([&] {
    require(omega, "omega");
    bool moved = false;
    *omega = to_model(model).omega({delta_star, ratio, alpha_s}, &moved);
    if (clamped != nullptr) *clamped = moved ? 1 : 0;
  });
}

int ssdrag_corrected(const ssdrag_model* model, const ssdrag_mixture* mix, double alpha_s, double alpha_b,
                     double slip, double delta, double* K) {
  return ssdrag_corrected_ex(model, mix, alpha_s, alpha_b, slip, delta, K, nullptr);
}

int ssdrag_corrected_ex(const ssdrag_model* model, const ssdrag_mixture* mix, double alpha_s, double alpha_b,
                        double slip, double delta, double* K, int* clamped) {
  return guarded([&] {
    require(K, "K");
    bool moved = false;
    *K = ssdrag::corrected_coefficient(to_model(model), to_mixture(mix), alpha_s, alpha_b, slip, delta, &moved);
    if (clamped != nullptr) *clamped = moved ? 1 : 0;
  });
}

int ssdrag_syamlal_n(const ssdrag_mixture* mix, size_t n, const double* alpha_s, const double* alpha_b,
                     const double* slip, double* K) {
  return guarded([&] { ssdrag::syamlal_coefficient_n(to_mixture(mix), n, alpha_s, alpha_b, slip, K); });
}

int ssdrag_corrected_n(const ssdrag_model* model, const ssdrag_mixture* mix, size_t n, const double* alpha_s,
                       const double* alpha_b, const double* slip, const double* delta, double* K) {
  return ssdrag_corrected_n_ex(model, mix, n, alpha_s, alpha_b, slip, delta, K, nullptr);
}

int ssdrag_corrected_n_ex(const ssdrag_model* model, const ssdrag_mixture* mix, size_t n, const double* alpha_s,
                          const double* alpha_b, const double* slip, const double* delta, double* K,
                          size_t* n_clamped) {
  return guarded([&] {
    const std::size_t c =
        ssdrag::corrected_coefficient_n(to_model(model), to_mixture(mix), n, alpha_s, alpha_b, slip, delta, K);
    if (n_clamped != nullptr) *n_clamped = c;
  });
}

int ssdrag_corrected_n_fields(const ssdrag_model* model, const ssdrag_mixture* mix, size_t n, const double* alpha_s,
                              const double* alpha_b, const double* slip, const double* delta, double* K,
                              double* omega, int* clamped, size_t* n_clamped) {
  return guarded([&] {
    const std::size_t c = ssdrag::detail::corrected_coefficient_n(to_model(model), to_mixture(mix), n, alpha_s,
                                                                  alpha_b, slip, delta, K, omega, clamped);
    if (n_clamped != nullptr) *n_clamped = c;
  });
}

int ssdrag_omega_covered(const ssdrag_model* model, double delta_star, double ratio, double alpha_s, int* covered) {
  return guarded([&] {
    require(covered, "covered");
    *covered = to_model(model).covers({delta_star, ratio, alpha_s}) ? 1 : 0;
  });
}

int ssdrag_covered_n(const ssdrag_model* model, const ssdrag_mixture* mix, size_t n, const double* alpha_s,
                     const double* alpha_b, const double* slip, const double* delta, int* covered,
                     size_t* n_uncovered) {
  return guarded([&] {
    const std::size_t u =
        ssdrag::detail::uncovered_cells_n(to_model(model), to_mixture(mix), n, alpha_s, alpha_b, slip, delta, covered);
    if (n_uncovered != nullptr) *n_uncovered = u;
  });
}

}  // extern "C"
