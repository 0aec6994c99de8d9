// SCOD through the skill library (LibraryUncertainty::kScod): on a random skill of the library's sizes whose
// calibration subset covers only some input features, the std relative to the uncalibrated one (the prior's,
// ‖J‖) is small on fresh inputs of that distribution and large on inputs of the same size elsewhere; the
// factors regenerate bit-identically into the cache, a cache made for another subset or stored under the
// wrong name is refused (refitted), and the uncertainty names parse.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "dataset_fixture.hpp"
#include "rollout_fixture.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/dynamics_model.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/scod_cache.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/skill_model.hpp"

namespace stap::nn {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr int kInputs = kStateDimension + kActionDimension;

// Rows whose features [first, first + 4) are uniform in ±1 and all others 0. (Wider supports or smaller values
// make the output bias's constant part of J, which every input shares, dominate ‖J‖ on a random network.)
MatrixF rows_on(int first, Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  MatrixF m = MatrixF::Zero(n, kInputs);
  for (Eigen::Index r = 0; r < n; ++r) {
    for (int c = first; c < first + 4; ++c) m(r, c) = float(uniform(rng, -1, 1));
  }
  return m;
}

// A "pick" library of random networks (the library's sizes) with a calibration subset on features 0..19.
struct ScodLibraryDir {
  TempDir dir;
  std::unique_ptr<test::RandomSkill> skill;
  ScodLibraryDir() {
    Rng rng(11);
    skill = test::random_skill("pick", 256, rng);
    SkillEnvironmentInfo info;
    info.skill = "pick";
    const std::string base = dir.file("library/pick/");
    fs::create_directories(base);
    save_model(base + "sac", skill_manifest("sac_skill", info),
               {{"actor", skill->skill.actor}, {"critic.0", skill->skill.critics[0]}, {"critic.1", skill->skill.critics[1]}});
    save_model(base + "dynamics", skill_manifest(kDynamicsKind, info), {{kDynamicsNetwork, skill->skill.dynamics}});
    write_calibration(rows_on(0, 512, 1));
  }
  void write_calibration(const MatrixF& rows) const {
    save_scod_calibration(dir.file("library/pick/") + kScodCalibrationFile, rows, {{"drawn_by", "test"}});
  }
  SkillLibraryOptions options() const {
    SkillLibraryOptions o;
    o.skills = {"pick"};
    o.uncertainty = LibraryUncertainty::kScod;
    o.scod_cache = dir.file("cache");
    o.scod.num_eigs = 40;
    o.scod.sketch_size = 100;
    return o;
  }
  std::unique_ptr<SkillLibrary> load() const { return SkillLibrary::load(dir.file("library"), options()); }
};

std::vector<float> stds(QUncertainty& u, const MatrixF& inputs) {
  std::vector<float> mean(static_cast<std::size_t>(inputs.rows())), std(mean.size());
  u.reserve(inputs.rows(), 1);
  u.evaluate(inputs, mean.data(), std.data(), 0);
  return std;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median of std / prior std (the SCOD std with every eigenvalue 0, i.e. sqrt(prior)·‖J‖).
double median_ratio(const LibrarySkill& skill, const MatrixF& inputs) {
  std::vector<ScodFactors> flat = static_cast<const ScodCritic&>(*skill.uncertainty).factors();
  for (ScodFactors& f : flat) f.eigenvalues.setZero();
  ScodCritic prior(skill.rollout.critics, flat, 1.0);
  const std::vector<float> calibrated = stds(*skill.uncertainty, inputs), uncalibrated = stds(prior, inputs);
  std::vector<double> ratio;
  for (std::size_t i = 0; i < calibrated.size(); ++i) ratio.push_back(calibrated[i] / uncalibrated[i]);
  return median(ratio);
}

TEST(ScodLibrary, StdRisesOffTheCalibrationDistribution) {
  const ScodLibraryDir d;
  const auto library = d.load();
  const LibrarySkill& pick = library->skill("pick");
  ASSERT_NE(pick.rollout.uncertainty, nullptr);
  const double in = median_ratio(pick, rows_on(0, 200, 2));    // fresh rows, same features
  const double out = median_ratio(pick, rows_on(40, 200, 3));  // same sizes, other features
  std::printf("std / prior std, median: in-distribution %.3f, off-distribution %.3f\n", in, out);
  // Measured: 0.19 and 0.41. Without factors (or with a wrong basis) both are near 1.
  EXPECT_LT(in, 0.35) << "the calibrated directions explain most of an in-distribution Jacobian";
  EXPECT_GT(out, 1.6 * in) << "in " << in << ", out " << out;
  // The absolute std rises too.
  std::vector<double> a, b;
  for (float s : stds(*pick.uncertainty, rows_on(0, 200, 2))) a.push_back(s);
  for (float s : stds(*pick.uncertainty, rows_on(40, 200, 3))) b.push_back(s);
  std::printf("std median: in-distribution %.4f, off-distribution %.4f\n", median(a), median(b));
  EXPECT_GT(median(b), 1.5 * median(a));  // measured 0.23 and 0.49
}

TEST(ScodLibrary, CacheRegeneratesBitIdentically) {
  const ScodLibraryDir d;
  const auto first = d.load();
  const LibrarySkill& pick = first->skill("pick");
  EXPECT_TRUE(pick.scod_regenerated);
  ASSERT_TRUE(fs::is_regular_file(pick.scod_cache_file));
  EXPECT_EQ(fs::path(pick.scod_cache_file).parent_path(), fs::path(d.dir.file("cache")));
  const std::string bytes = read_file(pick.scod_cache_file);
  EXPECT_FALSE(d.load()->skill("pick").scod_regenerated) << "the second load reads the cache";
  fs::remove(pick.scod_cache_file);
  const auto again = d.load();
  EXPECT_TRUE(again->skill("pick").scod_regenerated);
  EXPECT_EQ(again->skill("pick").scod_cache_file, pick.scod_cache_file);
  EXPECT_TRUE(read_file(pick.scod_cache_file) == bytes) << "refitted factors differ from the first fit";
}

TEST(ScodLibrary, StaleCacheIsRefused) {
  const ScodLibraryDir d;
  const std::string old_file = d.load()->skill("pick").scod_cache_file;
  const std::string old_bytes = read_file(old_file);
  // Another calibration subset: another key, so another file, fitted now.
  d.write_calibration(rows_on(0, 512, 9));
  const auto changed = d.load();
  const std::string new_file = changed->skill("pick").scod_cache_file;
  EXPECT_NE(new_file, old_file);
  EXPECT_TRUE(changed->skill("pick").scod_regenerated);
  // The old factors put under the new name (a stale or copied cache): their stored key is refused.
  fs::copy_file(old_file, new_file, fs::copy_options::overwrite_existing);
  const auto refused = d.load();
  EXPECT_TRUE(refused->skill("pick").scod_regenerated);
  EXPECT_FALSE(read_file(new_file) == old_bytes);
  // Other settings are another key as well.
  SkillLibraryOptions o = d.options();
  o.scod.num_eigs = 30;
  EXPECT_NE(SkillLibrary::load(d.dir.file("library"), o)->skill("pick").scod_cache_file, new_file);
}

TEST(ScodLibrary, MissingCalibrationSubsetIsAFileFormatError) {
  const ScodLibraryDir d;
  fs::remove(d.dir.file("library/pick/") + kScodCalibrationFile);
  try {
    d.load();
    FAIL() << "loaded without a calibration subset";
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("--method scod"), std::string::npos) << e.what();
  }
}

TEST(ScodLibrary, UncertaintyNames) {
  for (const std::string& n : library_uncertainty_names()) {
    EXPECT_EQ(library_uncertainty_name(parse_library_uncertainty(n)), n);
  }
  EXPECT_EQ(parse_library_uncertainty("scod"), LibraryUncertainty::kScod);
  try {
    parse_library_uncertainty("scod_ensemble");
    FAIL() << "an unknown name parsed";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("critic_heads"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stap::nn
