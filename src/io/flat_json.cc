#include <kolsky/io/flat_json.h>

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace kolsky::io
{
  namespace
  {
    // The summary is the frame's own output (io::Summary), so the reader
    // needs only what that writes: objects, numbers, strings, booleans and
    // arrays.
    class FlatJson
    {
    public:
      FlatJson(const std::string &text, std::vector<std::pair<std::string, double>> &numbers,
               std::map<std::string, std::string> &strings)
        : s_(text), numbers_(numbers), strings_(strings)
      {}

      void parse()
      {
        value("");
        space();
        if (i_ != s_.size())
          throw std::runtime_error("text after the JSON value");
      }

    private:
      void space()
      {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_])))
          ++i_;
      }
      char peek()
      {
        space();
        if (i_ >= s_.size())
          throw std::runtime_error("unexpected end of JSON");
        return s_[i_];
      }
      void expect(char c)
      {
        if (peek() != c)
          throw std::runtime_error(std::string("expected '") + c + "' at offset " + std::to_string(i_));
        ++i_;
      }
      std::string string_value()
      {
        expect('"');
        std::string out;
        while (i_ < s_.size() && s_[i_] != '"')
          {
            if (s_[i_] == '\\' && i_ + 1 < s_.size())
              {
                const char e = s_[++i_];
                if (e == 'n')
                  out += '\n';
                else if (e == 't')
                  out += '\t';
                else if (e == 'u' && i_ + 4 < s_.size())
                  out += char(std::stoi(s_.substr(i_ + 1, 4), nullptr, 16)), i_ += 4;
                else
                  out += e;
              }
            else
              out += s_[i_];
            ++i_;
          }
        expect('"');
        return out;
      }
      void value(const std::string &key)
      {
        const char c = peek();
        if (c == '{')
          {
            ++i_;
            if (peek() == '}')
              {
                ++i_;
                return;
              }
            while (true)
              {
                const std::string name = string_value();
                expect(':');
                value(key.empty() ? name : key + "." + name);
                if (peek() == ',')
                  {
                    ++i_;
                    continue;
                  }
                expect('}');
                return;
              }
          }
        if (c == '[')
          {
            // Arrays (a profile, a list of radii) are not table cells.
            int depth = 0;
            do
              {
                if (s_[i_] == '[')
                  ++depth;
                else if (s_[i_] == ']')
                  --depth;
                else if (s_[i_] == '"')
                  {
                    string_value();
                    continue;
                  }
                ++i_;
              }
            while (depth > 0 && i_ < s_.size());
            return;
          }
        if (c == '"')
          {
            strings_[key] = string_value();
            return;
          }
        if (s_.compare(i_, 4, "true") == 0)
          {
            numbers_.emplace_back(key, 1.0), i_ += 4;
            return;
          }
        if (s_.compare(i_, 5, "false") == 0)
          {
            numbers_.emplace_back(key, 0.0), i_ += 5;
            return;
          }
        if (s_.compare(i_, 4, "null") == 0)
          {
            numbers_.emplace_back(key, std::nan("")), i_ += 4;
            return;
          }
        std::size_t used = 0;
        const double v = std::stod(s_.substr(i_, 40), &used);
        numbers_.emplace_back(key, v);
        i_ += used;
      }

      const std::string &s_;
      std::size_t i_ = 0;
      std::vector<std::pair<std::string, double>> &numbers_;
      std::map<std::string, std::string> &strings_;
    };
  } // namespace

  void flatten_json(const std::string &text, std::vector<std::pair<std::string, double>> &numbers,
                    std::map<std::string, std::string> &strings)
  {
    FlatJson(text, numbers, strings).parse();
  }
} // namespace kolsky::io
