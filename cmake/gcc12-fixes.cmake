# The package's minimal fixes that let LIGGGHTS 3.8.0 compile with gcc 12.
# Each names its anchor text in the pristine source; a missing anchor stops
# the configure (see meltable_fix in LiggghtsStage.cmake).

# 1. utils.h: static_cast of a temporary ostringstream to a non-const
#    reference is rejected by current libstdc++; use a named local stream.
meltable_fix(utils.h "int_to_string temporary stream"
  "return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();"
  "std::ostringstream stream; stream << std::dec << a; return stream.str();")

# 2. finish.cpp: an ordered comparison of a pointer with 0; it means non-null.
meltable_fix(finish.cpp "numneigh pointer test"
  "if (neighbor->lists[m]->numneigh > 0) {"
  "if (neighbor->lists[m]->numneigh != NULL) {")
