# Warning flags as an INTERFACE target that cyclik's own targets link privately (not exported).
add_library(cyclik_warnings INTERFACE)
target_compile_options(cyclik_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  $<$<BOOL:${CYCLIK_WARNINGS_AS_ERRORS}>:-Werror>)
