add_library(mdplab_options INTERFACE)
target_compile_options(mdplab_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion
                       # GCC 12 false positives on std::string concatenation at -O2+ (PR105329;
                       # -Wstringop-overflow on "s" + std::to_string(i) in the test batches)
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow>)
if(MDPLAB_SANITIZE)
  # -O1 keeps the sanitized suite within minutes (Eigen at -O0 is tens of times slower) while
  # still reporting exact lines; _GLIBCXX_ASSERTIONS adds bounds checks to the standard library.
  # The asan preset compiles with -g1 (CMAKE_CXX_FLAGS_DEBUG): line tables and function names,
  # all a sanitizer report's stack needs, without the variable descriptions of -g that make the
  # compile and the link slower.
  #
  # A target with the property MDPLAB_SANITIZE_O0 compiles at -O0 instead: the CLI and lab test
  # harnesses, whose own code only starts processes or calls the lab and compares what comes
  # back (the code under test keeps -O1). Their Catch2 and json templates are what the
  # sanitized build spends most on; at -O0 they compile in about two thirds of the time.
  target_compile_options(mdplab_options INTERFACE
                         $<IF:$<BOOL:$<TARGET_PROPERTY:MDPLAB_SANITIZE_O0>>,-O0,-O1>
                         -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  # GCC 12 reports -Wmaybe-uninitialized inside libstdc++'s <regex> (std::function moved into
  # an NFA state) once the sanitizers' instrumentation is inlined around it: 22-40 warnings per
  # fresh build from the layer check and a unit-test batch, none in the Release build, which
  # keeps the warning. (GCC's manual: the sanitizers can make this warning report false
  # positives.) The sanitizers themselves check the reads it guesses at.
  target_compile_options(mdplab_options INTERFACE
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_compile_definitions(mdplab_options INTERFACE _GLIBCXX_ASSERTIONS)
  target_link_options(mdplab_options INTERFACE -fsanitize=address,undefined)
endif()
