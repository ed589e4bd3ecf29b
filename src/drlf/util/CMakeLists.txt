drlf_add_library(NAME util
  SRCS atomic_file.cc buffer_allocator.cc error.cc log.cc memory.cc parameter.cc progress.cc
       staged_folder.cc
  LINK fmt::fmt spdlog::spdlog TBB::tbb TBB::tbbmalloc Threads::Threads)
drlf_add_test(NAME util_test SRCS atomic_file_test.cc parallel_test.cc progress_test.cc staged_folder_test.cc
              LINK drlf::util)
