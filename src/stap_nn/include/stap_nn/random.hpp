#pragma once

/// @file
/// Random numbers with a portable, serialisable state: std::mt19937_64 (its sequence is fixed by the C++
/// standard) and conversions written here (the standard's distributions differ between libraries), so a seed
/// gives the same run everywhere and a checkpoint restores the generator exactly.

#include <cstdint>
#include <random>
#include <string>

namespace stap::nn {

using Rng = std::mt19937_64;

/// Uniform in [0, 1) with 53 random bits.
double uniform01(Rng& rng);
/// Uniform in [low, high).
double uniform(Rng& rng, double low, double high);
/// Standard normal by Box–Muller (one value per call, no cached second value, so the state is just `rng`).
double standard_normal(Rng& rng);
/// Uniform integer in [0, n), n ≥ 1, without modulo bias.
std::uint64_t uniform_index(Rng& rng, std::uint64_t n);

/// A well-mixed 64-bit seed for (seed, stream, index), e.g. the seed of training episode `index`.
/// SplitMix64-based; independent streams for different `stream` values.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

/// The generator's full state as text (the standard's operator<< format) and back.
/// @throws std::invalid_argument if the text is not a valid state.
std::string rng_state(const Rng& rng);
void set_rng_state(Rng& rng, const std::string& state);

}  // namespace stap::nn
