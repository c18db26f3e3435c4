#pragma once
// What this build is, for the ZIMP_SESSION event's build list: the project version, the git
// commit of the checkout at the last configure ("unknown" outside a checkout), and the compiler
// and flags that decide floating-point results ("GNU 12.2.0 x86_64 -O3").

namespace zimp {

const char* project_version();
const char* git_commit();
const char* float_flags();

}  // namespace zimp
