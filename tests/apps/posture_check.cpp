// posture_check: numeric checks of a posture document printed by `mopred chain decode` or
// `mopred example --json`, for the CLI tests (tests/apps/CMakeLists.txt).
//   posture_check POSTURE.json [--tol T] [--expect OTHER.json] [--lengths L.json]
//                 [--at MARKER x,y,z]...
// --expect: every marker of OTHER.json is in POSTURE.json at the same place (within T);
// --lengths: every link "A-B" of L.json's "lengths" object (a lengths or a parameter document)
//            has that length in POSTURE.json (within T);
// --at: MARKER is at x,y,z (within T).
// Every coordinate must be a finite number. Exit 0 if all hold, else 1 with the differences.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using nlohmann::json;

json load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return json::parse(in);
}

std::vector<double> point(const json& v, const std::string& what) {
  if (!v.is_array() || v.size() != 3) throw std::runtime_error(what + ": not [x, y, z]");
  std::vector<double> p;
  for (const json& c : v) {
    if (!c.is_number()) throw std::runtime_error(what + ": not a number: " + c.dump());
    p.push_back(c.get<double>());
    if (!std::isfinite(p.back())) throw std::runtime_error(what + ": not finite");
  }
  return p;
}

double dist(const std::vector<double>& a, const std::vector<double>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw std::runtime_error("usage: posture_check POSTURE.json [options]");
    const json doc = load(argv[1]);
    const json& pos = doc.at("positions");
    auto at = [&](const std::string& m) {
      if (!pos.contains(m)) throw std::runtime_error(std::string(argv[1]) + ": no marker " + m);
      return point(pos.at(m), m);
    };
    for (const auto& [name, value] : pos.items()) (void)point(value, name);  // all finite

    double tol = 1e-9;
    int failures = 0, checks = 0;
    auto check = [&](double err, const std::string& what) {
      ++checks;
      if (!(err <= tol)) {
        ++failures;
        std::cerr << "posture_check: " << what << ": off by " << err << " (tolerance " << tol << ")\n";
      }
    };
    for (int i = 2; i < argc; ++i) {
      const std::string opt = argv[i];
      if (i + 1 >= argc) throw std::runtime_error(opt + ": missing value");
      if (opt == "--tol") {
        tol = std::stod(argv[++i]);
      } else if (opt == "--expect") {
        const json other = load(argv[++i]);
        for (const auto& [name, value] : other.at("positions").items())
          check(dist(at(name), point(value, name)), "marker " + name);
      } else if (opt == "--lengths") {
        const json other = load(argv[++i]);
        for (const auto& [link, value] : other.at("lengths").items()) {
          const auto dash = link.find('-');
          const double got = dist(at(link.substr(0, dash)), at(link.substr(dash + 1)));
          check(std::abs(got - value.get<double>()), "link " + link);
        }
      } else if (opt == "--at") {
        if (i + 2 >= argc) throw std::runtime_error("--at MARKER x,y,z");
        const std::string m = argv[++i];
        std::vector<double> p(3);
        char c1 = 0, c2 = 0;
        std::istringstream s(argv[++i]);
        s >> p[0] >> c1 >> p[1] >> c2 >> p[2];
        check(dist(at(m), p), "marker " + m + " at " + argv[i]);
      } else {
        throw std::runtime_error("unknown option " + opt);
      }
    }
    if (checks == 0) throw std::runtime_error("nothing checked");
    std::cout << "posture_check: " << checks - failures << " of " << checks << " checks hold\n";
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "posture_check: " << e.what() << "\n";
    return 1;
  }
}
