#pragma once
// Where Kerb's data files are (MuJoCo models, PPO recipes, study files), for a build-tree binary,
// an installed one and a program that links the installed libraries alike. In order:
//   1. the environment variable (KERB_MODEL_DIR, KERB_RECIPE_DIR, KERB_STUDY_DIR), if set;
//   2. the source tree this build was made from, if it is still there;
//   3. the install prefix's share/kerb/<folder> this build was configured for;
//   4. share/kerb/<folder> beside the running program (../share/kerb from its bin/), for an
//      installed tree moved elsewhere.
// The first that exists wins; when none does, the answer is the first candidate, so the error a
// caller raises names a real place to put the files.
#include <string>
#include <vector>

namespace kerb::env {

enum class DataKind { kModels, kRecipes, kStudies };

std::string data_dir(DataKind kind);
// Every place data_dir() considers, in its order (for error messages).
std::vector<std::string> data_dir_candidates(DataKind kind);

}  // namespace kerb::env
