#include "core/internal/zip_entries.h"

#include <algorithm>
#include <cstdint>

#include <zlib.h>

#include "core/error.h"
#include "core/internal/assimp_guards.h"
#include "core/internal/one_line.h"

namespace posebench::core::internal {

bool ForEachZipEntry(std::string_view bytes, const std::string& where,
                     const std::function<void(const std::string&, const std::string&)>& visit) {
  constexpr uint64_t kMaxEntryBytes = uint64_t{256} << 20;
  if (bytes.size() < 22) return false;
  // The end-of-central-directory record, searched from the end like minizip (comment <= 64 KiB).
  size_t eocd = std::string_view::npos;
  for (size_t i = bytes.size() - 22 + 1; i-- > 0 && bytes.size() - i <= 22 + 0xffff;) {
    if (bytes.compare(i, 4, "PK\5\6") == 0) {
      eocd = i;
      break;
    }
  }
  if (eocd == std::string_view::npos) return false;
  const uint32_t entries = ReadLe(bytes, eocd + 10, 2);
  const uint64_t directory_size = ReadLe(bytes, eocd + 12, 4);
  const uint64_t directory_offset = ReadLe(bytes, eocd + 16, 4);
  if (directory_offset + directory_size > eocd) return false;  // Also zip64's 0xffffffff.
  // Bytes prepended to the archive shift every offset (minizip allows them too).
  const uint64_t shift = eocd - (directory_offset + directory_size);
  size_t pos = directory_offset + shift;
  for (uint32_t e = 0; e < entries; ++e) {
    if (pos + 46 > eocd || bytes.compare(pos, 4, "PK\1\2") != 0) return false;
    const uint32_t flags = ReadLe(bytes, pos + 8, 2);
    const uint32_t method = ReadLe(bytes, pos + 10, 2);
    const uint64_t compressed = ReadLe(bytes, pos + 20, 4);
    const uint64_t size = ReadLe(bytes, pos + 24, 4);
    const size_t name_length = ReadLe(bytes, pos + 28, 2);
    const size_t extra_length = ReadLe(bytes, pos + 30, 2);
    const size_t comment_length = ReadLe(bytes, pos + 32, 2);
    const uint64_t local = ReadLe(bytes, pos + 42, 4) + shift;
    if (pos + 46 + name_length > eocd) return false;
    const std::string name(bytes.substr(pos + 46, name_length));
    pos += 46 + name_length + extra_length + comment_length;
    if (size > kMaxEntryBytes) {
      throw Error::BadInput(
          where, StrCat("bad Collada archive: entry '", OneLine(name.substr(0, 60)), "' states ",
                        size, " bytes (at most ", kMaxEntryBytes, ")"));
    }
    if ((flags & 1) != 0 || (method != 0 && method != 8)) continue;  // minizip cannot read it.
    if (local + 30 > bytes.size() || bytes.compare(local, 4, "PK\3\4") != 0) continue;
    const uint64_t data = local + 30 + ReadLe(bytes, local + 26, 2) + ReadLe(bytes, local + 28, 2);
    if (data > bytes.size()) continue;
    const std::string_view input =
        bytes.substr(data, std::min<uint64_t>(compressed, bytes.size() - data));
    std::string output;
    if (method == 0) {
      output.assign(input.substr(0, std::min<uint64_t>(size, input.size())));
    } else {
      z_stream stream{};
      if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) continue;
      stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(input.data()));
      stream.avail_in = static_cast<uInt>(input.size());
      char chunk[1 << 16];
      int status = Z_OK;
      while (status == Z_OK && output.size() < size) {
        stream.next_out = reinterpret_cast<Bytef*>(chunk);
        stream.avail_out =
            static_cast<uInt>(std::min<uint64_t>(sizeof(chunk), size - output.size()));
        status = inflate(&stream, Z_NO_FLUSH);
        output.append(chunk, sizeof(chunk) - stream.avail_out);
        if (status == Z_OK && stream.avail_out != 0 && stream.avail_in == 0) break;
      }
      inflateEnd(&stream);
    }
    visit(name, output);
  }
  return true;
}

}  // namespace posebench::core::internal
