#include "cyclik/collision/allowed_collision_matrix.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/kinematics.hpp"

namespace cyclik {

const char* allowedReasonName(AllowedReason reason) {
  switch (reason) {
    case AllowedReason::kNotAllowed:
      return "checked";
    case AllowedReason::kAdjacent:
      return "adjacent";
    case AllowedReason::kAlways:
      return "always";
    case AllowedReason::kNever:
      return "never";
    case AllowedReason::kUser:
      return "user";
  }
  return "unknown";
}

AllowedCollisionMatrix::AllowedCollisionMatrix(std::vector<std::string> links)
    : links_(std::move(links)),
      reasons_(links_.size() * links_.size(), AllowedReason::kNotAllowed) {
  for (size_t i = 0; i < links_.size(); ++i) {
    for (size_t j = i + 1; j < links_.size(); ++j) {
      if (links_[i] == links_[j]) {
        throw std::invalid_argument("duplicate link '" + links_[i] +
                                    "' in an allowed-collision matrix");
      }
    }
  }
}

int AllowedCollisionMatrix::find(const std::string& link) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i] == link) return static_cast<int>(i);
  }
  return -1;
}

void AllowedCollisionMatrix::set(int a, int b, AllowedReason reason) {
  if (a < 0 || b < 0 || a >= size() || b >= size()) {
    throw std::invalid_argument("link index out of range in an allowed-collision matrix");
  }
  if (a == b) throw std::invalid_argument("a link cannot be paired with itself");
  const size_t n = links_.size();
  reasons_[static_cast<size_t>(a) * n + static_cast<size_t>(b)] = reason;
  reasons_[static_cast<size_t>(b) * n + static_cast<size_t>(a)] = reason;
}

void AllowedCollisionMatrix::set(const std::string& a, const std::string& b, AllowedReason reason) {
  const int i = find(a);
  const int j = find(b);
  if (i < 0 || j < 0) {
    throw std::invalid_argument("unknown link '" + (i < 0 ? a : b) +
                                "' in an allowed-collision matrix");
  }
  set(i, j, reason);
}

int AllowedCollisionMatrix::count() const {
  int n = 0;
  for (int a = 0; a < size(); ++a) {
    for (int b = a + 1; b < size(); ++b) n += allowed(a, b) ? 1 : 0;
  }
  return n;
}

int AllowedCollisionMatrix::count(AllowedReason reason) const {
  int n = 0;
  for (int a = 0; a < size(); ++a) {
    for (int b = a + 1; b < size(); ++b) n += this->reason(a, b) == reason ? 1 : 0;
  }
  return n;
}

namespace {

std::vector<std::string> linkNames(const CollisionModel& model) {
  std::vector<std::string> names;
  for (const CollisionLink& link : model.links()) names.push_back(link.name);
  return names;
}

}  // namespace

AllowedCollisionMatrix adjacentLinksMatrix(const CollisionModel& model) {
  AllowedCollisionMatrix acm(linkNames(model));
  for (size_t i = 0; i < model.links().size(); ++i) {
    const int parent = model.links()[i].parent;
    if (parent >= 0) acm.set(static_cast<int>(i), parent, AllowedReason::kAdjacent);
  }
  return acm;
}

AllowedCollisionMatrix mergeAllowedCollisions(AllowedCollisionMatrix acm,
                                              const AllowedCollisionMatrix& added) {
  if (acm.links() != added.links()) {
    throw std::invalid_argument("the allowed-collision matrices are over different links");
  }
  for (int a = 0; a < acm.size(); ++a) {
    for (int b = a + 1; b < acm.size(); ++b) {
      if (added.allowed(a, b) && !acm.allowed(a, b)) acm.set(a, b, added.reason(a, b));
    }
  }
  return acm;
}

AllowedCollisionMatrix generateAllowedCollisionMatrix(const CollisionModel& model, Rng& rng,
                                                      const AcmGenerationOptions& options,
                                                      AcmGenerationReport* report) {
  if (options.samples < 1) throw std::invalid_argument("samples must be at least 1");
  if (!(options.always_fraction > 0.0 && options.always_fraction <= 1.0)) {
    throw std::invalid_argument("always_fraction must be in (0, 1]");
  }
  const AllowedCollisionMatrix adjacent = adjacentLinksMatrix(model);
  // Sample with every non-adjacent pair checked.
  const CollisionModel sampling = model.withAllowedCollisions(adjacent);
  CollisionData data(sampling);
  const int n = static_cast<int>(model.links().size());
  std::vector<int> counts(static_cast<size_t>(n) * static_cast<size_t>(n), 0);
  const KinematicModel& kinematics = model.kinematics();
  VectorXd q(kinematics.nq());
  std::vector<CollisionPair> pairs;
  CollisionScope self_only;
  self_only.world = false;
  for (int s = 0; s < options.samples; ++s) {
    randomConfiguration(kinematics, rng, q);
    forwardKinematics(kinematics, data.kinematics(), q);
    collidingPairs(sampling, data, data.kinematics(), pairs, self_only);
    for (const CollisionPair& p : pairs) {
      ++counts[static_cast<size_t>(p.link) * static_cast<size_t>(n) + static_cast<size_t>(p.other)];
    }
  }

  AllowedCollisionMatrix acm = adjacent;
  const double always = options.always_fraction * options.samples;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (adjacent.allowed(a, b)) continue;
      const AllowedReason previous = model.allowedCollisions().reason(a, b);
      const int c =
          counts[static_cast<size_t>(a) * static_cast<size_t>(n) + static_cast<size_t>(b)];
      if (previous == AllowedReason::kUser) {
        acm.set(a, b, AllowedReason::kUser);
      } else if (c >= always - 1e-9) {
        acm.set(a, b, AllowedReason::kAlways);
      } else if (c == 0 && options.allow_never) {
        acm.set(a, b, AllowedReason::kNever);
      }
    }
  }
  if (report != nullptr) {
    report->samples = options.samples;
    report->collisions.assign(counts.size(), 0);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        const int c =
            counts[static_cast<size_t>(a) * static_cast<size_t>(n) + static_cast<size_t>(b)];
        report
            ->collisions[static_cast<size_t>(a) * static_cast<size_t>(n) + static_cast<size_t>(b)] =
            c;
        report
            ->collisions[static_cast<size_t>(b) * static_cast<size_t>(n) + static_cast<size_t>(a)] =
            c;
      }
    }
  }
  return acm;
}

// ----------------------------------------------------------------------------------------------
// The file

namespace {

bool validName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (c == '#' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
      return false;
    }
  }
  return true;
}

std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::string current;
  for (char c : line) {
    if (c == '#') break;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
      if (!current.empty()) out.push_back(std::move(current));
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) out.push_back(std::move(current));
  return out;
}

}  // namespace

std::string formatAllowedCollisionMatrix(const AllowedCollisionMatrix& acm,
                                         const std::string& robot) {
  std::string text = "# cyclik allowed-collision matrix: pairs of links self collision skips\n";
  text += "cyclik_acm 1\n";
  if (!robot.empty()) {
    if (!validName(robot)) {
      throw std::invalid_argument("robot name '" + robot + "' has whitespace or '#'");
    }
    text += "robot " + robot + "\n";
  }
  text += "# allow LINK_A LINK_B REASON (adjacent, always, never, user)\n";
  for (int a = 0; a < acm.size(); ++a) {
    for (int b = a + 1; b < acm.size(); ++b) {
      if (!acm.allowed(a, b)) continue;
      for (const std::string* name :
           {&acm.links()[static_cast<size_t>(a)], &acm.links()[static_cast<size_t>(b)]}) {
        if (!validName(*name)) {
          throw std::invalid_argument("link name '" + *name + "' has whitespace or '#'");
        }
      }
      text += "allow " + acm.links()[static_cast<size_t>(a)] + " " +
              acm.links()[static_cast<size_t>(b)] + " " + allowedReasonName(acm.reason(a, b)) +
              "\n";
    }
  }
  return text;
}

void saveAllowedCollisionMatrix(const AllowedCollisionMatrix& acm, const std::string& robot,
                                const std::string& path) {
  writeTextFile(path, formatAllowedCollisionMatrix(acm, robot));
}

AllowedCollisionMatrix parseAllowedCollisionMatrix(const std::string& text,
                                                   const CollisionModel& model,
                                                   const std::string& source_name) {
  AllowedCollisionMatrix acm(linkNames(model));
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  bool robot_seen = false;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> t = tokens(line);
    if (t.empty()) continue;
    const std::string where = "line " + std::to_string(number);
    if (!header) {
      if (t.size() != 2 || t[0] != "cyclik_acm") {
        throw Error(source_name, where, "the file does not start with 'cyclik_acm 1'",
                    "an allowed-collision matrix file starts with the line 'cyclik_acm 1'");
      }
      if (t[1] != "1") {
        throw Error(source_name, where, "unsupported format version '" + t[1] + "'",
                    "this cyclik reads version 1");
      }
      header = true;
      continue;
    }
    if (t[0] == "robot") {
      if (t.size() != 2) throw Error(source_name, where, "'robot' takes one name");
      if (robot_seen) throw Error(source_name, where, "a second 'robot' line");
      robot_seen = true;
      if (t[1] != model.robotName()) {
        throw Error(source_name, where,
                    "the matrix is for robot '" + t[1] + "', the model is robot '" +
                        model.robotName() + "'");
      }
      continue;
    }
    if (t[0] != "allow") {
      throw Error(source_name, where, "unknown entry '" + t[0] + "'",
                  "entries are 'robot NAME' and 'allow LINK_A LINK_B REASON'");
    }
    if (t.size() != 4) {
      throw Error(source_name, where, "'allow' takes two links and a reason",
                  "allow LINK_A LINK_B REASON, REASON one of adjacent, always, never, user");
    }
    AllowedReason reason = AllowedReason::kUser;
    if (t[3] == "adjacent") {
      reason = AllowedReason::kAdjacent;
    } else if (t[3] == "always") {
      reason = AllowedReason::kAlways;
    } else if (t[3] == "never") {
      reason = AllowedReason::kNever;
    } else if (t[3] != "user") {
      throw Error(source_name, where, "unknown reason '" + t[3] + "'",
                  "reasons are adjacent, always, never and user");
    }
    if (t[1] == t[2]) throw Error(source_name, where, "link '" + t[1] + "' is paired with itself");
    int index[2];
    for (int k = 0; k < 2; ++k) {
      const std::string& name = t[static_cast<size_t>(k) + 1];
      index[k] = acm.find(name);
      if (index[k] < 0 && !model.isUrdfLink(name)) {
        throw Error(source_name, where + ", link '" + name + "'",
                    "robot '" + model.robotName() + "' has no link '" + name + "'",
                    "the matrix was made for another robot or the link was renamed");
      }
    }
    if (index[0] >= 0 && index[1] >= 0) acm.set(index[0], index[1], reason);
  }
  if (!header) throw Error(source_name, "line 1", "the file is empty; 'cyclik_acm 1' expected");
  return acm;
}

AllowedCollisionMatrix loadAllowedCollisionMatrix(const std::string& path,
                                                  const CollisionModel& model) {
  const std::string text = readTextFile(path);
  return parseAllowedCollisionMatrix(text, model, path);
}

}  // namespace cyclik
