#pragma once

/// The allowed-collision matrix (ACM): the pairs of robot links that self-collision checks skip,
/// each with the reason it is allowed, and its generation by sampling as MoveIt's setup
/// assistant does it.
///
/// File format (text, UTF-8, one entry per line; `#` starts a comment; tokens separated by
/// spaces or tabs; link names may not contain whitespace or `#`):
///
///     # cyclik allowed-collision matrix
///     cyclik_acm 1
///     robot panda
///     allow panda_link0 panda_link1 adjacent
///     allow panda_leftfinger panda_rightfinger always
///     allow panda_link0 panda_link7 never
///
/// The first entry must be `cyclik_acm 1` (format version). `robot NAME` (optional, once) must
/// match the robot the matrix is loaded for. Each `allow A B REASON` allows the pair of links A
/// and B (in either order); REASON is one of `adjacent`, `always`, `never`, `user`. Pairs not
/// listed are checked. A link named in the file must be a link of the robot (links without
/// geometry are accepted and have no effect).

#include <cstdint>
#include <string>
#include <vector>

#include "cyclik/kinematics/random.hpp"

namespace cyclik {

class CollisionModel;

/// Why a pair of links is not checked.
enum class AllowedReason : std::uint8_t {
  kNotAllowed = 0,  ///< the pair is checked
  kAdjacent,        ///< joined by a joint (possibly through links without geometry)
  kAlways,          ///< in collision in (nearly) every sampled configuration
  kNever,           ///< in collision in no sampled configuration
  kUser,            ///< allowed by the user
};

/// "checked", "adjacent", "always", "never" or "user".
const char* allowedReasonName(AllowedReason reason);

/// A symmetric matrix over a list of link names. Allocates only when built or edited.
class AllowedCollisionMatrix {
 public:
  AllowedCollisionMatrix() = default;
  /// Every pair checked. @throws std::invalid_argument for duplicate names.
  explicit AllowedCollisionMatrix(std::vector<std::string> links);

  int size() const { return static_cast<int>(links_.size()); }
  const std::vector<std::string>& links() const { return links_; }
  /// Index of a link by name, or -1.
  int find(const std::string& link) const;

  /// @pre 0 <= a, b < size()
  AllowedReason reason(int a, int b) const {
    return reasons_[static_cast<size_t>(a) * links_.size() + static_cast<size_t>(b)];
  }
  bool allowed(int a, int b) const { return reason(a, b) != AllowedReason::kNotAllowed; }

  /// Allows (or, with kNotAllowed, checks again) the pair a, b.
  /// @throws std::invalid_argument for an index out of range or a == b.
  void set(int a, int b, AllowedReason reason);
  /// The same by name. @throws std::invalid_argument for an unknown name.
  void set(const std::string& a, const std::string& b, AllowedReason reason);

  /// Number of allowed pairs (a < b), in all or for one reason.
  int count() const;
  int count(AllowedReason reason) const;

  bool operator==(const AllowedCollisionMatrix& other) const {
    return links_ == other.links_ && reasons_ == other.reasons_;
  }
  bool operator!=(const AllowedCollisionMatrix& other) const { return !(*this == other); }

 private:
  std::vector<std::string> links_;
  std::vector<AllowedReason> reasons_;  // row-major size x size, symmetric
};

/// How generateAllowedCollisionMatrix() samples.
struct AcmGenerationOptions {
  /// Random configurations, uniform in the joint limits (MoveIt's default density: 10000).
  int samples = 10000;
  /// A pair in collision in at least this share of the samples is allowed as kAlways
  /// (MoveIt: 0.95).
  double always_fraction = 0.95;
  /// Allow pairs in collision in none of the samples as kNever. Such pairs are then never
  /// checked: a collision rarer than about 1 / samples goes unnoticed (MoveIt's trade-off).
  bool allow_never = true;
};

/// What the sampling saw: collisions[a * n + b] is the number of samples with links a and b
/// (indices into the model's links()) in collision; adjacent pairs are not counted.
struct AcmGenerationReport {
  int samples = 0;
  std::vector<int> collisions;
};

/// The matrix of the model's links: adjacent pairs (joined by a joint, or through links without
/// geometry), then pairs found by sampling to be always (kAlways) or never (kNever) in
/// collision. Entries the model's current matrix has for other reasons (kUser) are kept.
/// Deterministic for a given RNG state.
/// @throws std::invalid_argument if samples < 1 or always_fraction is not in (0, 1].
AllowedCollisionMatrix generateAllowedCollisionMatrix(const CollisionModel& model, Rng& rng,
                                                      const AcmGenerationOptions& options = {},
                                                      AcmGenerationReport* report = nullptr);

/// The adjacency part alone (what a loaded CollisionModel starts with).
AllowedCollisionMatrix adjacentLinksMatrix(const CollisionModel& model);

/// `acm` with the pairs `added` allows allowed too, for the reason `added` gives; a pair `acm`
/// allows already keeps its reason. E.g. a model's matrix (its adjacent pairs) with a loaded
/// file's pairs: mergeAllowedCollisions(model.allowedCollisions(), loadAllowedCollisionMatrix(
/// path, model)).
/// @throws std::invalid_argument if the two matrices are not over the same links.
AllowedCollisionMatrix mergeAllowedCollisions(AllowedCollisionMatrix acm,
                                              const AllowedCollisionMatrix& added);

/// The matrix in the file format above; `robot` names the robot (empty: no robot line).
/// @throws std::invalid_argument for link names with whitespace or '#'.
std::string formatAllowedCollisionMatrix(const AllowedCollisionMatrix& acm,
                                         const std::string& robot);
/// Writes formatAllowedCollisionMatrix(acm, robot) to `path`.
/// @throws cyclik::Error(path, ...) if the file cannot be written.
void saveAllowedCollisionMatrix(const AllowedCollisionMatrix& acm, const std::string& robot,
                                const std::string& path);

/// Reads a matrix for `model` (over its links()) from text in the file format: the file's pairs
/// alone (the model's own matrix, e.g. its adjacent pairs, is not in it unless the file lists
/// them; add to it with mergeAllowedCollisions()).
/// @throws cyclik::Error(source_name, "line N", ...) for syntax errors, an unknown version,
/// reason or link, a pair of a link with itself, or another robot's name.
AllowedCollisionMatrix parseAllowedCollisionMatrix(const std::string& text,
                                                   const CollisionModel& model,
                                                   const std::string& source_name = "<string>");
/// The same from a file. @throws cyclik::Error(path, ...) also if it cannot be read.
AllowedCollisionMatrix loadAllowedCollisionMatrix(const std::string& path,
                                                  const CollisionModel& model);

}  // namespace cyclik
