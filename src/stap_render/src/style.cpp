#include <cctype>
#include <cstdint>
#include <string>
#include <utility>

#include "stap_render/render.hpp"

namespace stap::render {

bool operator==(const Color& a, const Color& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
bool operator!=(const Color& a, const Color& b) { return !(a == b); }

namespace {

struct NamedColor {
  const char* word;
  Color color;
};

constexpr NamedColor kNamedColors[] = {
    {"blue", {40, 95, 225}},    {"red", {215, 45, 40}},       {"yellow", {240, 205, 30}},
    {"cyan", {20, 195, 215}},   {"green", {50, 165, 70}},     {"orange", {245, 140, 30}},
    {"purple", {140, 60, 180}}, {"magenta", {210, 50, 170}},  {"white", {240, 240, 240}},
    {"black", {45, 45, 45}},    {"grey", {150, 150, 150}},    {"gray", {150, 150, 150}},
};

// Boxes without a colour word: muted colours unlike the named ones, the hook, the rack and the arm.
constexpr Color kFallbackPalette[] = {
    {0, 128, 128}, {128, 128, 0}, {235, 130, 160}, {185, 95, 40}, {45, 55, 125}, {150, 200, 60},
};

std::uint32_t fnv1a(const std::string& text) {
  std::uint32_t hash = 2166136261u;
  for (const char c : text) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 16777619u;
  }
  return hash;
}

}  // namespace

Color object_color(const std::string& name, ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kTable:
      return {226, 212, 184};
    case ObjectKind::kRack:
      return {160, 112, 70};
    case ObjectKind::kHook:
      return {125, 95, 160};
    case ObjectKind::kBox:
      break;
  }
  // The colour word that appears first in the (lower-cased) name.
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::size_t best = std::string::npos;
  Color color{};
  for (const auto& named : kNamedColors) {
    const std::size_t at = lower.find(named.word);
    if (at != std::string::npos && (best == std::string::npos || at < best)) {
      best = at;
      color = named.color;
    }
  }
  if (best != std::string::npos) return color;
  constexpr std::size_t n = sizeof(kFallbackPalette) / sizeof(kFallbackPalette[0]);
  return kFallbackPalette[fnv1a(name) % n];
}

}  // namespace stap::render
