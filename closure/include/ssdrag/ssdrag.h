/* ssdrag.h - the C API of the ssdrag closure library.
 *
 * Coarse-grid corrected Syamlal solid-solid drag for Euler-Euler solvers. Every function returns a status
 * (0 = success, see SSDRAG_* below); results go out through pointers and are written only on success,
 * except the arrays of the batched calls (K[], omega[], clamped[], covered[]): on failure their contents are
 * undefined (cells
 * are checked and written in blocks; the block with the bad cell is not written, earlier ones may be).
 * ssdrag_last_error() gives the message of the calling thread's last failure (a successful call leaves it
 * unchanged, like errno: read it after a status other than SSDRAG_OK). No C++ exception crosses
 * this boundary. SI units: diameters and delta [m], densities [kg/m^3], slip = |u_b - u_s| [m/s],
 * K [kg m^-3 s^-1] such that the force on the small phase per unit volume is K (u_b - u_s).
 */
#ifndef SSDRAG_H
#define SSDRAG_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Status codes. */
#define SSDRAG_OK 0
#define SSDRAG_ERR_INVALID_ARGUMENT 1 /* NaN, negative or impossible input; null pointer */
#define SSDRAG_ERR_OUT_OF_VALIDITY 2  /* outside the model's validity box in strict mode */
#define SSDRAG_ERR_MODEL_FILE 3       /* model file missing, unreadable or malformed */
#define SSDRAG_ERR_UNKNOWN_NAME 4     /* no built-in model of that name (ssdrag_model_builtin); an unknown form
                                         in a model file is SSDRAG_ERR_MODEL_FILE, an unknown rdf
                                         SSDRAG_ERR_INVALID_ARGUMENT */
#define SSDRAG_ERR_INTERNAL 5         /* anything else (out of memory, a bug) */

/* g0 forms (ssdrag_mixture.rdf); see radial_distribution.hpp for the formulas. */
#define SSDRAG_RDF_LEBOWITZ 0
#define SSDRAG_RDF_MANSOORI 1
#define SSDRAG_RDF_CARNAHAN_STARLING 2

/* Validity policies (ssdrag_model_set_policy). */
#define SSDRAG_POLICY_CLAMP 0
#define SSDRAG_POLICY_STRICT 1

typedef struct ssdrag_mixture {
  double d_s, d_b;     /* small and big particle diameters [m] */
  double rho_s, rho_b; /* material densities [kg/m^3] */
  double restitution;  /* e in [0, 1] */
  double friction;     /* mu_f >= 0 */
  int rdf;             /* g0 form: 0 = Lebowitz (the paper's), others as SSDRAG_RDF_* */
  double max_packing;  /* limit on alpha_s + alpha_b inside g0, in (0, 1); 0 selects 0.64 */
} ssdrag_mixture;      /* a zero-initialised struct plus the six numbers is valid */

typedef struct ssdrag_model ssdrag_model;

/* The library's version string, e.g. "0.2.0" (the library linked, not the header compiled against). */
const char *ssdrag_version(void);

/* Models: the built-in default (a new handle each call), or a TOML model file. Free with ssdrag_model_free. */
int ssdrag_model_default(ssdrag_model **out);
int ssdrag_model_load(const char *path, ssdrag_model **out);
/* A built-in model by name: "default" or "dense" (for cells up to alpha_s = 0.47; data/models/README.md);
   SSDRAG_ERR_UNKNOWN_NAME, naming the valid ones, for another. A new handle each call. */
int ssdrag_model_builtin(const char *name, ssdrag_model **out);
void ssdrag_model_free(ssdrag_model *model);
/* SSDRAG_POLICY_CLAMP (default) or SSDRAG_POLICY_STRICT; a handle is not to be changed while in use. */
int ssdrag_model_set_policy(ssdrag_model *model, int policy);
/* The model's form name (a static string, valid for the life of the program). */
int ssdrag_model_form(const ssdrag_model *model, const char **name);
/* Validity box: lo/hi of delta_star, ratio, alpha_s, in that order (6 numbers). */
int ssdrag_model_validity(const ssdrag_model *model, double box[6]);
/* *has = 1 when the model carries a coverage (where in its validity box the fit had data), else 0. */
int ssdrag_model_has_coverage(const ssdrag_model *model, int *has);
/* The coverage's nodes (coverage.hpp): *n_nodes receives their number (0 for a model without a coverage).
 * The five arrays (all NULL to ask for the number only, else all of at least `capacity` entries) receive per
 * node delta_star (ascending) and the alpha_s and r range of its points. capacity < *n_nodes with arrays
 * is an error that names the size needed. */
int ssdrag_model_coverage(const ssdrag_model *model, size_t capacity, size_t *n_nodes, double *delta_star,
                          double *alpha_s_min, double *alpha_s_max, double *ratio_min, double *ratio_max);

/* The message of this thread's last failure ("" if none yet); successful calls do not clear it. */
const char *ssdrag_last_error(void);
const char *ssdrag_strerror(int status);

int ssdrag_g0(const ssdrag_mixture *mix, double alpha_s, double alpha_b, double *g0);
int ssdrag_syamlal(const ssdrag_mixture *mix, double alpha_s, double alpha_b, double slip, double *K);
int ssdrag_omega(const ssdrag_model *model, double delta_star, double ratio, double alpha_s, double *omega);
/* As ssdrag_omega; *clamped is set to 1 when the point was moved into the validity box, else 0. */
int ssdrag_omega_ex(const ssdrag_model *model, double delta_star, double ratio, double alpha_s, double *omega,
                    int *clamped);
int ssdrag_corrected(const ssdrag_model *model, const ssdrag_mixture *mix, double alpha_s, double alpha_b,
                     double slip, double delta, double *K);
/* As ssdrag_corrected; *clamped (may be NULL) is set to 1 when omega's point was moved into the validity box,
   else 0 (0 also for a cell with K = 0, where omega is not evaluated). */
int ssdrag_corrected_ex(const ssdrag_model *model, const ssdrag_mixture *mix, double alpha_s, double alpha_b,
                        double slip, double delta, double *K, int *clamped);
int ssdrag_syamlal_n(const ssdrag_mixture *mix, size_t n, const double *alpha_s, const double *alpha_b,
                     const double *slip, double *K);
int ssdrag_corrected_n(const ssdrag_model *model, const ssdrag_mixture *mix, size_t n, const double *alpha_s,
                       const double *alpha_b, const double *slip, const double *delta, double *K);
/* As ssdrag_corrected_n; *n_clamped (may be NULL) receives the number of clamped cells. */
int ssdrag_corrected_n_ex(const ssdrag_model *model, const ssdrag_mixture *mix, size_t n,
                          const double *alpha_s, const double *alpha_b, const double *slip,
                          const double *delta, double *K, size_t *n_clamped);

/* As ssdrag_corrected_n_ex, with per-cell fields for a solver's diagnostics (each array may be NULL, else n
 * entries; undefined on failure, as K): omega[i] = the factor applied, K_cg / K_sb (omega at the cell's point
 * clamped into the validity box; 1 where K = 0, alpha_s, alpha_b or slip 0), clamped[i] = 1 where that point
 * was moved into the box, else 0 (the cells *n_clamped counts). K is bit for bit ssdrag_corrected_n's. */
int ssdrag_corrected_n_fields(const ssdrag_model *model, const ssdrag_mixture *mix, size_t n,
                              const double *alpha_s, const double *alpha_b, const double *slip,
                              const double *delta, double *K, double *omega, int *clamped, size_t *n_clamped);
/* Coverage: a point is covered when omega there rests on the model's data (an interpolation, not an
 * extrapolation): inside the validity box and, for a model with a coverage, inside it; a model without a
 * coverage covers its whole box. The validity policy does not apply (strict mode does not fail here).
 * *covered = 1 when (delta_star, ratio, alpha_s) is covered, else 0; inputs checked as by ssdrag_omega. */
int ssdrag_omega_covered(const ssdrag_model *model, double delta_star, double ratio, double alpha_s, int *covered);
/* Per cell, the point ssdrag_corrected_n evaluates (before any clamp): covered[i] = 1 or 0 (covered may be
 * NULL; undefined on failure); *n_uncovered (may be NULL) receives the number of 0s. Cells with K = 0
 * (alpha_s, alpha_b or slip 0) count as covered. Cells are validated as by ssdrag_corrected_n. */
int ssdrag_covered_n(const ssdrag_model *model, const ssdrag_mixture *mix, size_t n, const double *alpha_s,
                     const double *alpha_b, const double *slip, const double *delta, int *covered,
                     size_t *n_uncovered);

#ifdef __cplusplus
}
#endif

#endif /* SSDRAG_H */
