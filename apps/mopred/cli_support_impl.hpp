#pragma once
#include <exception>
#include <iostream>

namespace mopred::cli {

template <typename F>
int run_reporting(const std::string& command, F&& body) {
  try {
    body();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mopred " << command << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mopred::cli
