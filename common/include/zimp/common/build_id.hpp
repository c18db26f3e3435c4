#pragma once
// What this build is, for the ZIMP_SESSION event's build list: the project version and the git
// commit of the checkout at the last configure ("unknown" outside a checkout).

namespace zimp {

const char* project_version();
const char* git_commit();

}  // namespace zimp
