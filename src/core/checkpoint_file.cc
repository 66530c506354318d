#include <kolsky/core/binary_record.h>
#include <kolsky/core/checkpoint_file.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

namespace kolsky::core
{
  namespace
  {
    // The layout: magic, the payload's length, the payload (header and
    // sections), the payload's FNV-1a 64.
    constexpr char magic[] = "KOLSKY-CHECKPOINT-3";

    std::string payload(const Checkpoint &c)
    {
      BinaryWriter w;
      const CheckpointHeader &h = c.header;
      w.str(h.scene);
      w.pod(h.particles), w.pod(h.contacts), w.pod(h.parameters_digest), w.pod(h.step), w.pod(h.time);
      w.pod(std::uint64_t(c.sections.size()));
      for (const auto &[name, bytes] : c.sections)
        w.str(name), w.str(bytes);
      return w.bytes();
    }

    Checkpoint parse_payload(const std::string &bytes, const std::string &path)
    {
      Checkpoint c;
      BinaryReader r(bytes, "checkpoint '" + path + "'");
      CheckpointHeader &h = c.header;
      r.str(h.scene);
      r.pod(h.particles), r.pod(h.contacts), r.pod(h.parameters_digest), r.pod(h.step), r.pod(h.time);
      std::uint64_t n = 0;
      r.pod(n);
      for (std::uint64_t k = 0; k < n; ++k)
        {
          std::pair<std::string, std::string> section;
          r.str(section.first), r.str(section.second);
          c.sections.push_back(std::move(section));
        }
      r.expect_end();
      return c;
    }
  } // namespace

  const std::string &Checkpoint::section(const std::string &name) const
  {
    for (const auto &[n, bytes] : sections)
      if (n == name)
        return bytes;
    throw InputError("checkpoint of scene '" + header.scene + "' has no section '" + name + "'");
  }

  std::uint64_t fnv1a_64(std::string_view bytes)
  {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char b : bytes)
      {
        h ^= b;
        h *= 1099511628211ull;
      }
    return h;
  }

  void write_checkpoint(const std::string &path, const Checkpoint &checkpoint)
  {
    const std::string body = payload(checkpoint);
    BinaryWriter frame;
    frame.pod(std::uint64_t(body.size()));
    const std::uint64_t checksum = fnv1a_64(body);
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw InputError("checkpoint '" + path + "': cannot be created");
      out.write(magic, sizeof(magic));
      out.write(frame.bytes().data(), std::streamsize(frame.bytes().size()));
      out.write(body.data(), std::streamsize(body.size()));
      out.write(reinterpret_cast<const char *>(&checksum), sizeof(checksum));
      out.flush();
      if (!out)
        throw InputError("checkpoint '" + path + "': writing failed (disk full?)");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw InputError("checkpoint '" + path + "': cannot be renamed into place");
  }

  Checkpoint read_checkpoint(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw CheckpointError(path, "it cannot be opened");
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
      throw CheckpointError(path, "it cannot be read");
    if (file.size() < sizeof(magic) || file.compare(0, sizeof(magic), std::string(magic, sizeof(magic))) != 0)
      throw CheckpointError(path, "it is not a Kolsky checkpoint (its first bytes are not '" + std::string(magic) +
                                    "'; checkpoints of other Kolsky versions are not read)");
    std::uint64_t length = 0, checksum = 0;
    const std::size_t body_at = sizeof(magic) + sizeof(length);
    if (file.size() >= body_at)
      std::memcpy(&length, file.data() + sizeof(magic), sizeof(length));
    if (file.size() < body_at || length != file.size() - body_at - sizeof(checksum))
      throw CheckpointError(path, "it is truncated or has bytes added (" + std::to_string(file.size()) +
                                    " bytes, not the length its header gives)");
    std::memcpy(&checksum, file.data() + body_at + length, sizeof(checksum));
    const std::string body = file.substr(body_at, length);
    if (fnv1a_64(body) != checksum)
      throw CheckpointError(path, "it is damaged: its checksum does not match its contents");
    return parse_payload(body, path);
  }
} // namespace kolsky::core
