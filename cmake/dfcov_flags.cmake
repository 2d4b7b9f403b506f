# Warning set for every target of the project.
function(dfcov_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wnull-dereference -Wdouble-promotion -Wformat=2)
  if(DFCOV_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The rules of the restricted controller code, enforced by the compiler where it can:
# no exceptions, no RTTI, no thread-safe statics (they would call into the runtime),
# and Eigen forbidden to allocate (EIGEN_NO_MALLOC asserts on any heap use).
function(dfcov_restricted target)
  dfcov_warnings(${target})
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics)
  target_compile_definitions(${target} PUBLIC EIGEN_NO_MALLOC EIGEN_NO_IO)
endfunction()
