#include "editor/recovery.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "sky_core/style_json.h"

namespace sky::editor {
namespace fs = std::filesystem;

std::string writeRecoveryFile(const std::string& file, const StyleDocument& document) {
  nlohmann::ordered_json recovery;
  recovery["format"] = kRecoveryFormatName;
  recovery["version"] = 1;
  // Absolute, so that a later session started from another folder still finds the file.
  std::error_code ec;
  const fs::path absolute = document.untitled() ? fs::path() : fs::absolute(document.path(), ec);
  recovery["documentPath"] = ec ? document.path() : absolute.lexically_normal().string();
  recovery["style"] = styleToJson(document.style());
  const std::string temp = file + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << recovery.dump(2) << "\n";
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      return "cannot write the recovery file " + temp + ": " + std::strerror(errno);
    }
  }
  fs::rename(temp, file, ec);
  if (ec) {
    fs::remove(temp, ec);
    return "cannot write the recovery file " + file + ": " + ec.message();
  }
  return "";
}

RecoveryReadResult readRecoveryFile(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return {std::nullopt, "cannot read the recovery file " + file};
  const nlohmann::json recovery = nlohmann::json::parse(text.str(), nullptr, false);
  if (recovery.is_discarded() || !recovery.is_object() || recovery.value("format", "") != kRecoveryFormatName ||
      !recovery.contains("style") || !recovery["style"].is_object())
    return {std::nullopt, file + ": not an AOAS recovery file"};
  StyleLoadResult loaded = parseStyle(recovery["style"].dump(), file + "#/style");
  if (!loaded.ok()) return {std::nullopt, loaded.errors.front()};
  const auto path = recovery.find("documentPath");
  const std::string documentPath = (path != recovery.end() && path->is_string()) ? path->get<std::string>() : "";
  return {RecoveredSession{std::move(*loaded.style), documentPath}, ""};
}

std::string removeRecoveryFile(const std::string& file) {
  std::error_code ec;
  fs::remove(file, ec);
  return ec ? "cannot remove the recovery file " + file + ": " + ec.message() : "";
}

RecoveryAction AutosaveSchedule::next(double now, std::uint64_t revision, bool dirty) const {
  if (!dirty) return fileWritten_ ? RecoveryAction::Remove : RecoveryAction::None;
  if (revision == writtenRevision_ || now - lastWrite_ < interval_) return RecoveryAction::None;
  return RecoveryAction::Write;
}

void AutosaveSchedule::written(double now, std::uint64_t revision) {
  lastWrite_ = now;
  writtenRevision_ = revision;
  fileWritten_ = true;
}

void AutosaveSchedule::removed() {
  fileWritten_ = false;
  writtenRevision_ = 0;
}

}  // namespace sky::editor
