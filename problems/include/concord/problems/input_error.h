#pragma once
// Bad input from a file or the command line: the message names the field
// path (e.g. `agents[2].x0`), the value and the rule it breaks. The command
// line turns it into exit status 2. It is io::InputError, the one input
// error every reader throws (concord/io/input_error.h), under the name the
// problems module has always used.

#include "concord/io/input_error.h"

namespace concord::problems {

using InputError = io::InputError;

}  // namespace concord::problems
