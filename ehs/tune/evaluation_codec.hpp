#pragma once
/// \file Scored candidates as bytes, to travel between MPI ranks (io/mpi_batch.hpp): every
/// field of an Evaluation, its metrics by the registry (analysis/metric_registry.hpp), with
/// its windows, final cycle and moves. Both ends are the same build, so numbers travel in the
/// machine's own byte order.

#include <string>
#include <vector>

#include "ehs/tune/tuner.hpp"

namespace ehs::tune {

/// The candidates as bytes.
[[nodiscard]] std::string pack_evaluations(const std::vector<Evaluation>& evaluations);
/// pack_evaluations' bytes back; throws std::runtime_error when they are cut short or run over.
[[nodiscard]] std::vector<Evaluation> unpack_evaluations(const std::string& bytes);

/// A list of byte strings as one, and back (the searches of a stage, broadcast together).
[[nodiscard]] std::string pack_strings(const std::vector<std::string>& parts);
[[nodiscard]] std::vector<std::string> unpack_strings(const std::string& bytes);

}  // namespace ehs::tune
