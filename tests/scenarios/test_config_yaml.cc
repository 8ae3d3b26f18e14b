// YAML configuration loading: the shipped configs and every kind of error (with file and line).
#include <gtest/gtest.h>

#include <filesystem>

#include "../test_util.h"
#include "motron/config/config_yaml.h"
#include "motron/config/split.h"
#include "motron/error.h"

namespace motron::cli {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config_yaml(text, "/tmp/x/cfg.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "model:\n"
    "  skeleton: h36m\n"
    "  fps: 25\n"
    "  history: 10\n"
    "  horizon: 5\n"
    "train:\n"
    "  train_data: [data/S1, /abs/S7]\n";

TEST(ConfigYaml, MinimalFileGetsDefaultsAndResolvedPaths) {
  const ConfigFile c = parse_config_yaml(kMinimal, "/tmp/x/cfg.yaml");
  EXPECT_EQ(c.model.history, 10);
  EXPECT_EQ(c.model.horizon, 5);
  EXPECT_EQ(c.model.latent, 5);
  EXPECT_EQ(c.train.batch_size, 32);
  ASSERT_EQ(c.train.train_data.size(), 2u);
  EXPECT_EQ(c.train.train_data[0], "/tmp/x/data/S1");  // relative to the config file
  EXPECT_EQ(c.train.train_data[1], "/abs/S7");
  EXPECT_EQ(c.train.out_dir, "runs/default");  // relative to the working directory
}

TEST(ConfigYaml, UnknownKeyNamesFieldAndLine) {
  const std::string e = error_of(std::string(kMinimal) + "  bach_size: 3\n");
  EXPECT_NE(e.find("/tmp/x/cfg.yaml:8:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'train.bach_size'"), std::string::npos) << e;
  const std::string s = error_of(std::string(kMinimal) + "eval:\n  x: 1\n");
  EXPECT_NE(s.find("cfg.yaml:8:"), std::string::npos) << s;
  EXPECT_NE(s.find("unknown section 'eval'"), std::string::npos) << s;
}

TEST(ConfigYaml, MissingRequiredField) {
  const std::string e = error_of(
      "model:\n  skeleton: h36m\n  fps: 25\n  horizon: 5\n"
      "train:\n  train_data: [a]\n");
  EXPECT_NE(e.find("cfg.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("missing required field 'model.history'"), std::string::npos) << e;
  EXPECT_NE(error_of("model:\n  skeleton: h36m\n  fps: 25\n  history: 3\n  horizon: 5\n")
                .find("missing section 'train:'"),
            std::string::npos);
}

TEST(ConfigYaml, OutOfRangeValuesNameFieldAndLine) {
  std::string e = error_of(
      "model:\n  skeleton: h36m\n  fps: 25\n  history: 1\n  horizon: 5\n"
      "train:\n  train_data: [a]\n");
  EXPECT_NE(e.find("cfg.yaml:4: model.history must be >= 2"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  batch_size: 0\n");
  EXPECT_NE(e.find("cfg.yaml:8: train.batch_size must be >= 1"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  learning_rate: -0.1\n");
  EXPECT_NE(e.find("cfg.yaml:8: train.learning_rate must be >= 0"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  node_dropout: 1.5\n");
  EXPECT_NE(e.find("train.node_dropout must be in [0, 1]"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  seed: -4\n");
  EXPECT_NE(e.find("cfg.yaml:8: train.seed must be a non-negative integer"), std::string::npos)
      << e;
}

TEST(ConfigYaml, WrongTypesAndSyntaxErrors) {
  std::string e = error_of(std::string(kMinimal) + "  mirror: maybe\n");
  EXPECT_NE(e.find("cfg.yaml:8: train.mirror must be true or false"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  batch_size: 3.5\n");
  EXPECT_NE(e.find("train.batch_size must be an integer"), std::string::npos) << e;
  e = error_of("model:\n  skeleton: [h36m\n");
  EXPECT_NE(e.find("cfg.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "  batch_size: 3\n  batch_size: 4\n");
  EXPECT_NE(e.find("repeated"), std::string::npos) << e;
}

// Found while writing fuzz/fuzz_config_yaml (docs/FUZZING.md): a key that is a list, a mapping or
// null escaped as yaml-cpp's TypedBadConversion instead of a motron::Error.
TEST(ConfigYaml, NonScalarKeysAreCleanErrors) {
  std::string e = error_of("{[a]: 1}\n");
  EXPECT_NE(e.find("cfg.yaml:1: a section must be a plain name"), std::string::npos) << e;
  e = error_of("~: 1\n");
  EXPECT_NE(e.find("a section must be a plain name"), std::string::npos) << e;
  e = error_of("model:\n  ? [a, b]\n  : 1\ntrain: {}\n");
  EXPECT_NE(e.find("cfg.yaml:2: a field of section 'model' must be a plain name"),
            std::string::npos)
      << e;
  e = error_of(std::string(kMinimal) + "  {x: 1}: 2\n");
  EXPECT_NE(e.find("cfg.yaml:8: a field of section 'train' must be a plain name"),
            std::string::npos)
      << e;
}

TEST(ConfigYaml, MissingFileIsAnError) {
  EXPECT_THROW(load_config_yaml("/nonexistent/cfg.yaml"), Error);
}

TEST(ConfigYaml, ShippedConfigsLoad) {
  const ConfigFile h = load_config_yaml(test::source_path("configs/h36m.yaml"));
  EXPECT_EQ(h.model.skeleton, "h36m");
  EXPECT_EQ(h.model.fps, 25);
  EXPECT_EQ(h.model.history, 50);
  EXPECT_EQ(h.model.horizon, 25);
  EXPECT_EQ(h.train.batch_size, 32);
  EXPECT_EQ(h.train.seed, 52345u);
  EXPECT_TRUE(h.train.mirror);
  ASSERT_EQ(h.train.train_data.size(), 5u);
  EXPECT_EQ(std::filesystem::path(h.train.train_data[0]).filename(), "S1");
  EXPECT_EQ(std::filesystem::path(h.train.val_data[0]).filename(), "S6");
  // ../../shared/data/... relative to configs/ is the repository's sibling folder "shared".
  EXPECT_EQ(std::filesystem::path(h.train.train_data[0]).parent_path(),
            std::filesystem::path(test::source_path("../shared/data/h36m")).lexically_normal());

  const ConfigFile g = load_config_yaml(test::source_path("configs/h36m_gen.yaml"));
  EXPECT_EQ(g.model.skeleton, "h36m-dynamic-root");
  EXPECT_EQ(g.model.fps, 50);
  EXPECT_EQ(g.model.history, 25);
  EXPECT_EQ(g.model.horizon, 100);
  EXPECT_EQ(g.train.curriculum_iterations, 10000);

  const ConfigFile a = load_config_yaml(test::source_path("configs/amass.yaml"));
  EXPECT_EQ(a.model.encoder_hidden, 128);
  EXPECT_EQ(a.train.batch_size, 128);
  EXPECT_FALSE(a.train.mirror);

  const ConfigFile s = load_config_yaml(test::source_path("configs/sim_h36m.yaml"));
  EXPECT_TRUE(s.model.position);
  EXPECT_TRUE(s.train.yaw_augment);
  EXPECT_EQ(s.model.effective_velocity_factor(), 25.0);

  const ConfigFile t = load_config_yaml(test::source_path("configs/tiny.yaml"));
  EXPECT_LE(t.model.encoder_hidden, 16);
}

}  // namespace
}  // namespace motron::cli

// config::split_fields (motron/config/split.h): the one splitter of --set keys and CSV lines.
namespace motron::config {
namespace {

using Fields = std::vector<std::string>;

TEST(SplitFields, PlainKeepsEmptyFields) {
  EXPECT_EQ(split_fields("safety.samples", '.'), (Fields{"safety", "samples"}));
  EXPECT_EQ(split_fields("occlusion.0.rate", '.'), (Fields{"occlusion", "0", "rate"}));
  EXPECT_EQ(split_fields("a..b.", '.'), (Fields{"a", "", "b", ""}));
  EXPECT_EQ(split_fields("", '.'), (Fields{""}));
  // Without a quote character a quote is an ordinary character.
  EXPECT_EQ(split_fields("a.\"b.c\"", '.'), (Fields{"a", "\"b", "c\""}));
}

TEST(SplitFields, CsvQuotesHoldSeparatorsAndDoubledQuotes) {
  EXPECT_EQ(split_fields("r0001,mae_l2,400,all,0.25", ',', '"'),
            (Fields{"r0001", "mae_l2", "400", "all", "0.25"}));
  EXPECT_EQ(split_fields("x,\"a,\"\"b\"\"\",y", ',', '"'), (Fields{"x", "a,\"b\"", "y"}));
  EXPECT_EQ(split_fields("\"\",,", ',', '"'), (Fields{"", "", ""}));
  // A NUL is data, not a quote, when no quote character is given.
  const std::string nul("a\0,b", 4);
  EXPECT_EQ(split_fields(nul, ','), (Fields{std::string("a\0", 2), "b"}));
}

}  // namespace
}  // namespace motron::config
