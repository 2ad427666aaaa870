#pragma once
/// @file pick_assets.h
/// The files of the picker page, embedded into the lsmap binary at build time
/// (tools/pick/CMakeLists.txt generates their table with `.incbin`), so the
/// installed tool needs no files beside it.

#include <cstddef>
#include <string>
#include <vector>

namespace lsmap::pick {

/// One embedded file, served at `url`.
struct Asset {
  const char* url;   ///< "/app.js"; the page itself is "/index.html"
  const char* data;  ///< the file's bytes
  std::size_t size;  ///< byte count
};

/// The Content-Type of a URL, from its extension (.html, .js, .css); JavaScript
/// is `application/javascript; charset=utf-8`, which httplib does not compress.
std::string mime_type(const std::string& url);

/// Every embedded file.
const std::vector<Asset>& assets();

/// The asset served at `url` ("/" means "/index.html"), or null.
const Asset* find_asset(const std::string& url);

/// True if three.js was found in tools/pick/web/node_modules when lsmap was
/// configured; otherwise "/index.html" is a page saying so.
bool three_bundled();

}  // namespace lsmap::pick
