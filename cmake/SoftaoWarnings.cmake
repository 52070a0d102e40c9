# Warnings every softao target compiles with; SOFTAO_WERROR turns them into errors (CI does).
add_library(softao_warnings INTERFACE)
target_compile_options(softao_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion -Wformat=2
  $<$<BOOL:${SOFTAO_WERROR}>:-Werror>)
