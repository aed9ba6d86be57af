#pragma once
/// \file ssdrag.hpp
/// \brief The whole C++ API of the ssdrag closure library.
#include "ssdrag/corrected.hpp"
#include "ssdrag/correction.hpp"
#include "ssdrag/correction_registry.hpp"
#include "ssdrag/error.hpp"
#include "ssdrag/mixture.hpp"
#include "ssdrag/model_file.hpp"
#include "ssdrag/radial_distribution.hpp"
#include "ssdrag/syamlal.hpp"
#include "ssdrag/version.hpp"
