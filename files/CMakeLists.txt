# thicket::files: writing files safely (files/atomic_file.h), the one writer every module uses,
# and reading mapped files that may shrink (files/mapped_read.h).
add_library(thicket_files atomic_file.cpp mapped_read.cpp)
add_library(thicket::files ALIAS thicket_files)
target_include_directories(thicket_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(thicket_files PRIVATE thicket_warnings)
