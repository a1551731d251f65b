// The `mbl` executable: the command line over MBL's own vocabularies and goal-modules.
#include "app/builtins.h"

int main(int argc, char** argv) { return mbl::Main(argc, argv, mbl::Builtins()); }
