// What the Slurm backend decides without a controller: each submission's task list is its own,
// however close together two submissions come.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "studies/slurm_backend.h"

namespace fs = std::filesystem;

TEST(SlurmSubmission, SubmissionsInOneSecondFromOneProcessGetTheirOwnTaskLists) {
  const fs::path out = fs::temp_directory_path() / ("kerb_tokens_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // Five claims come within one second (the token's clock) nearly always; each must still name a
  // list of its own, created by the claim, or a later submission would overwrite an earlier
  // array's list while its tasks are still pending.
  std::set<std::string> tokens;
  for (int i = 0; i < 5; ++i) {
    const std::string tok = kerb::studies::claim_submission_token(out.string());
    EXPECT_TRUE(tokens.insert(tok).second) << "token given twice: " << tok;
    EXPECT_TRUE(fs::exists(out / "slurm" / (tok + ".tasks.json"))) << tok;
  }
  std::size_t lists = 0;
  for (const auto& e : fs::directory_iterator(out / "slurm")) lists += e.path().string().ends_with(".tasks.json");
  EXPECT_EQ(lists, 5u);
  fs::remove_all(out);
}
