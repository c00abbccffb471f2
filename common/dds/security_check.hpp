#pragma once
// Checks a participant's security files before Fast DDS sees them, because Fast DDS refuses a bad
// set with no reason at all (a tampered permissions file: "Cannot create participant due to
// initialization error") or a vague one. Throws DdsError naming the file and the reason: the
// certificate is expired, not yet valid or from another CA; a document's signature does not verify;
// the identity's subject is not in its permissions; the permissions' validity is over.
#include "dds/security_setup.hpp"

namespace pf::dds {

void check_security_files(const SecurityFiles& files);

}  // namespace pf::dds
