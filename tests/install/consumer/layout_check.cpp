// Compiled, not run, with AVX-512 flags (-march=x86-64-v4), where Eigen would align its
// fixed-size objects to 64 bytes: cdist's flags pin that to the library's 16, so a program
// built so sees cdist's classes with the library's layout (an audit found Motion::center()
// and ccdBatch's queries read at the wrong offsets, and a toc reported after the contact).
// Without those flags pose.hpp refuses to compile (install_test.cmake checks both).
#include <cdist/ccd/ccd.hpp>

static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 16, "Eigen's static alignment is the library's");
static_assert(alignof(cdist::Pose) == 16, "a Pose is laid out as in the library");
static_assert(alignof(cdist::ccd::Motion) == 16 && alignof(cdist::ccd::CcdQuery) == 16,
              "motions and batch queries are laid out as in the library");

int layoutCheck() { return int(sizeof(cdist::ccd::CcdQuery)); }
