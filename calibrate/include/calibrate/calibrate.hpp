#pragma once
/// \file calibrate.hpp
/// \brief The whole C++ API of ssdrag::calibrate (see calibrate/README.md).
///
/// Typical use:
/// \code{.cpp}
/// using namespace ssdrag::calibrate;
/// FitSpec spec;                                   // or load_fit_spec("fit.toml", spec)
/// const Dataset data = load_dataset({"r5.h5", "r10.h5", "r15.h5"}, spec.exclude);
/// const Calibration cal = calibrate(data, spec);  // every registered form, ranked
/// write_model_file(make_model(cal.best(), data, spec), "model.toml");  // atomic, like ssdrag::save_model
/// write_report("report", data, cal, spec, {});
/// \endcode
#include "calibrate/bootstrap.hpp"
#include "calibrate/calibration.hpp"
#include "calibrate/dataset.hpp"
#include "calibrate/error.hpp"
#include "calibrate/fit.hpp"
#include "calibrate/fit_spec.hpp"
#include "calibrate/hash.hpp"
#include "calibrate/output.hpp"
#include "calibrate/report.hpp"
#include "calibrate/run_file.hpp"
#include "calibrate/selection.hpp"
#include "calibrate/synthetic.hpp"
