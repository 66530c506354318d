#pragma once

// Plain values, arrays and strings packed into a byte string and read back
// in the same order: the payload of a checkpoint. The bytes are the
// machine's own (a checkpoint is read by the build and machine that wrote it).

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kolsky::core
{
  class BinaryWriter
  {
  public:
    template <class T>
    void pod(const T &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      bytes_.append(reinterpret_cast<const char *>(&v), sizeof(T));
    }
    template <class T>
    void vec(const std::vector<T> &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      pod(std::uint64_t(v.size()));
      if (!v.empty())
        bytes_.append(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
    }
    void str(const std::string &s)
    {
      pod(std::uint64_t(s.size()));
      bytes_.append(s);
    }
    const std::string &bytes() const { return bytes_; }

  private:
    std::string bytes_;
  };

  /// Reads what a BinaryWriter wrote. Throws InputError "WHAT: ..." when the
  /// bytes end early or a length is larger than the bytes left.
  class BinaryReader
  {
  public:
    BinaryReader(std::string_view bytes, std::string what)
      : bytes_(bytes)
      , what_(std::move(what))
    {}
    template <class T>
    void pod(T &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      std::memcpy(&v, take(sizeof(T)), sizeof(T));
    }
    template <class T>
    void vec(std::vector<T> &v)
    {
      static_assert(std::is_trivially_copyable_v<T>);
      const std::uint64_t n = length(sizeof(T));
      v.resize(n);
      if (n)
        std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    }
    void str(std::string &s)
    {
      const std::uint64_t n = length(1);
      s.assign(take(n), n);
    }
    /// Reads an array into `v`, which the reader's caller has sized as this
    /// run's (a state restored into parts built again); InputError when the
    /// bytes hold another length.
    template <class T>
    void vec_of_size(std::vector<T> &v)
    {
      const std::size_t expected = v.size();
      vec(v);
      if (v.size() != expected)
        fail("it holds an array of " + std::to_string(v.size()) + " values where this run has " +
             std::to_string(expected));
    }
    /// InputError unless every byte was read.
    void expect_end() const;

  private:
    const char *take(std::size_t n);
    std::uint64_t length(std::size_t element_size);
    [[noreturn]] void fail(const std::string &what) const;

    std::string_view bytes_;
    std::size_t at_ = 0;
    std::string what_;
  };
} // namespace kolsky::core
