// motron-sim export-model and model-info carry the checkpoint's iteration, from version-1
// training states (tests/data/legacy/) and from version-2 exports.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "../test_util.h"
#include "motron/model/checkpoint.h"

namespace motron {
namespace {

std::string legacy(const std::string& name) {
  return test::source_path("tests/data/legacy/" + name);
}

TEST(ExportModel, KeepsTheIterationOfAVersion1TrainingState) {
  MOTRON_REQUIRE_CLI();
  const std::string out = test::scratch_dir("cli_export_model") + "/model.ckpt";
  const test::CliRun r =
      test::run_cli("export-model " + legacy("checkpoint_v1_training.ckpt") + " " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("33 parameters, trained 123 iterations"), std::string::npos) << r.out;
  const Checkpoint in = load_checkpoint(legacy("checkpoint_v1_training.ckpt"));
  const Checkpoint c = load_checkpoint(out);
  EXPECT_EQ(c.format_version, checkpoint_version_for(c.model));
  EXPECT_FALSE(c.has_training_state);
  EXPECT_EQ(c.iteration, 123);
  ASSERT_EQ(c.params.size(), in.params.size());
  for (size_t b = 0; b < c.params.size(); ++b)
    EXPECT_EQ(std::memcmp(c.params[b].data.data(), in.params[b].data.data(),
                          4 * in.params[b].data.size()),
              0);
  // Exporting the export keeps the iteration and the bytes.
  const std::string again = out + ".again";
  ASSERT_EQ(test::run_cli("export-model " + out + " " + again).status, 0);
  EXPECT_EQ(test::read_file(again), test::read_file(out));
}

TEST(ExportModel, Version1ExportHasAnUnknownIteration) {
  MOTRON_REQUIRE_CLI();
  const std::string out = test::scratch_dir("cli_export_model_v1") + "/model.ckpt";
  const test::CliRun r =
      test::run_cli("export-model " + legacy("checkpoint_v1_inference.ckpt") + " " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("iteration unknown"), std::string::npos) << r.out;
  EXPECT_EQ(load_checkpoint(out).iteration, -1);
}

TEST(ModelInfo, ShowsFormatVersionAndIteration) {
  MOTRON_REQUIRE_CLI();
  const std::string out = test::scratch_dir("cli_model_info_iteration") + "/model.ckpt";
  ASSERT_EQ(
      test::run_cli("export-model " + legacy("checkpoint_v1_training.ckpt") + " " + out).status, 0);
  test::CliRun r = test::run_cli("model-info " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("(format version " + std::to_string(kCheckpointVersionIdentityStart) + ")"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("iteration: 123, inference only"), std::string::npos) << r.out;
  r = test::run_cli("model-info " + legacy("checkpoint_v1_training.ckpt"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("(format version 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("iteration: 123, full training state"), std::string::npos) << r.out;
  // A version-1 export does not record its iteration.
  r = test::run_cli("model-info " + legacy("checkpoint_v1_inference.ckpt"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("iteration: unknown"), std::string::npos) << r.out;
}

// --average-with: the weighted average written element by element (a checkpoint and a copy with
// every parameter doubled, weights 0.25 / 0.75: 1.75 times the first), and the refusals.
TEST(ExportModel, AverageWithWeighsEveryParameter) {
  MOTRON_REQUIRE_CLI();
  const std::string dir = test::scratch_dir("cli_export_average");
  Checkpoint a = load_checkpoint(legacy("checkpoint_v1_training.ckpt"));
  Checkpoint b = a;
  for (TensorBlock& blk : b.params)
    for (float& v : blk.data) v *= 2.0f;
  b.training.iteration = 200;
  save_checkpoint(dir + "/b.ckpt", b);
  test::CliRun r =
      test::run_cli("export-model " + legacy("checkpoint_v1_training.ckpt") + " " + dir +
                    "/avg.ckpt --average-with " + dir + "/b.ckpt --weights 0.25,0.75");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("the average of 2 checkpoints, trained 200 iterations"), std::string::npos)
      << r.out;
  const Checkpoint avg = load_checkpoint(dir + "/avg.ckpt");
  EXPECT_FALSE(avg.has_training_state);
  ASSERT_EQ(avg.params.size(), a.params.size());
  for (size_t k = 0; k < a.params.size(); ++k)
    for (size_t i = 0; i < a.params[k].data.size(); ++i)
      EXPECT_FLOAT_EQ(avg.params[k].data[i], 1.75f * a.params[k].data[i]) << k << "," << i;

  r = test::run_cli("export-model " + legacy("checkpoint_v1_training.ckpt") + " " + dir +
                    "/x.ckpt --weights 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--weights needs --average-with"), std::string::npos) << r.out;
  Checkpoint c = a;
  c.model.horizon += 1;
  save_checkpoint(dir + "/c.ckpt", c);
  r = test::run_cli("export-model " + legacy("checkpoint_v1_training.ckpt") + " " + dir +
                    "/x.ckpt --average-with " + dir + "/c.ckpt");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find(dir + "/c.ckpt: model.horizon differs"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.ckpt"));
}

}  // namespace
}  // namespace motron
