#include "zimp/common/build_id.hpp"

namespace zimp {

const char* project_version() { return ZIMP_PROJECT_VERSION; }
const char* git_commit() { return ZIMP_GIT_COMMIT; }
const char* float_flags() { return ZIMP_FLOAT_FLAGS; }

}  // namespace zimp
