# cmake -DINPUT=file -DOUTPUT=file.cpp -DNAME=kName -P embed_text.cmake
# Writes a C++ source that defines dfcov::sim::report_page::NAME as the bytes of INPUT, so that
# the report's page text is compiled into dfsim (edited as ordinary .html/.css/.js files).
file(READ "${INPUT}" text)
string(FIND "${text}" ")dfcov_embed\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )dfcov_embed\"")
endif()
get_filename_component(source_name "${INPUT}" NAME)
file(WRITE "${OUTPUT}"
  "// Generated from ${source_name} by embed_text.cmake: edit that file, not this one.\n"
  "#include \"report/report_page.hpp\"\n"
  "namespace dfcov::sim::report_page {\n"
  "const char ${NAME}[] = R\"dfcov_embed(${text})dfcov_embed\";\n"
  "}  // namespace dfcov::sim::report_page\n")
