#include "cyclik/kinematics/error.hpp"

#include <utility>

namespace cyclik {
namespace {

std::string formatError(const std::string& file, const std::string& element,
                        const std::string& message, const std::string& hint) {
  std::string text;
  if (!file.empty()) text += file + ": ";
  if (!element.empty()) text += element + ": ";
  text += message;
  if (!hint.empty()) text += " (hint: " + hint + ")";
  return text;
}

}  // namespace

Error::Error(std::string file, std::string element, std::string message, std::string hint)
    : std::runtime_error(formatError(file, element, message, hint)),
      file_(std::move(file)),
      element_(std::move(element)),
      message_(std::move(message)),
      hint_(std::move(hint)) {}

Error Error::withFile(std::string file) const {
  return Error(std::move(file), element_, message_, hint_);
}

}  // namespace cyclik
