#include "app/commands.h"
namespace caldem::app {
int command_validate(const Args&) { return 2; }
}
