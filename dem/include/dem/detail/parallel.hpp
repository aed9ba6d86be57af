#pragma once
/// \file parallel.hpp
/// \brief When the reference engine opens an OpenMP region (the fast engine steps on one thread: see
/// FastSimulation::Impl::advance). Results never depend on this (every parallel loop writes
/// disjoint outputs, sums run in a fixed order), so the threshold is purely a cost decision: below it the
/// fork/join and barrier cost more than the loop, and on a loaded machine spinning threads can be slower
/// than one thread by an order of magnitude.
#include <cstddef>

namespace ssdrag::dem::detail {

/// Loops shorter than this run on the calling thread.
inline constexpr std::size_t kMinParallelItems = 2048;

/// True if a loop of n items with the given thread count should open a parallel region.
constexpr bool go_parallel(int threads, std::size_t n) { return threads > 1 && n >= kMinParallelItems; }

}  // namespace ssdrag::dem::detail
