#include "pick_assets.h"

namespace lsmap::pick {

std::string mime_type(const std::string& url) {
  auto ends = [&url](const std::string& ext) {
    return url.size() >= ext.size() && url.compare(url.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  // Not text/javascript: Debian's httplib brotli-compresses every text/* body
  // on the fly (quality 11: seconds for three.js), which a loopback server does
  // not need; it leaves this spelling alone.
  if (ends(".js")) return "application/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

const Asset* find_asset(const std::string& url) {
  const std::string key = url == "/" ? "/index.html" : url;
  for (const Asset& a : assets()) {
    if (key == a.url) return &a;
  }
  return nullptr;
}

}  // namespace lsmap::pick
