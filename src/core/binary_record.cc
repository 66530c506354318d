#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>

namespace kolsky::core
{
  const char *BinaryReader::take(std::size_t n)
  {
    if (n > bytes_.size() - at_)
      fail("it ends early");
    const char *p = bytes_.data() + at_;
    at_ += n;
    return p;
  }

  std::uint64_t BinaryReader::length(std::size_t element_size)
  {
    std::uint64_t n = 0;
    pod(n);
    if (n > (bytes_.size() - at_) / element_size)
      fail("it names an array longer than the bytes left");
    return n;
  }

  void BinaryReader::expect_end() const
  {
    if (at_ != bytes_.size())
      fail("it holds more bytes than its contents");
  }

  void BinaryReader::fail(const std::string &what) const { throw InputError(what_ + ": " + what); }
} // namespace kolsky::core
