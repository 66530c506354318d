#include <kolsky/io/summary.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace kolsky::io
{
  std::string json_string(const std::string &s)
  {
    std::string out = "\"";
    for (const char c : s)
      switch (c)
        {
          case '"': out += "\\\""; break;
          case '\\': out += "\\\\"; break;
          case '\n': out += "\\n"; break;
          case '\t': out += "\\t"; break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
              }
            else
              out += c;
        }
    return out + "\"";
  }

  namespace
  {
    std::vector<std::string> split_key(const std::string &key)
    {
      std::vector<std::string> parts;
      std::stringstream ss(key);
      for (std::string p; std::getline(ss, p, '.');)
        parts.push_back(p);
      return parts;
    }

    std::string number_text(double v)
    {
      if (!std::isfinite(v))
        return "null"; // JSON has no NaN or infinity
      std::ostringstream os;
      os << std::setprecision(10) << v;
      return os.str();
    }

    struct ValueWriter
    {
      std::string operator()(double v) const { return number_text(v); }
      std::string operator()(std::int64_t v) const { return std::to_string(v); }
      std::string operator()(bool v) const { return v ? "true" : "false"; }
      std::string operator()(const std::string &v) const { return json_string(v); }
      std::string operator()(const std::vector<double> &v) const
      {
        std::string out = "[";
        for (std::size_t i = 0; i < v.size(); ++i)
          out += (i ? ", " : "") + number_text(v[i]);
        return out + "]";
      }
    };
  } // namespace

  void Summary::put(const std::string &key, Value value)
  {
    for (auto &[k, v] : entries_)
      if (k == key)
        {
          v = std::move(value);
          return;
        }
    entries_.emplace_back(key, std::move(value));
  }

  bool Summary::has(const std::string &key) const
  {
    for (const auto &e : entries_)
      if (e.first == key)
        return true;
    return false;
  }

  double Summary::number(const std::string &key) const
  {
    for (const auto &[k, v] : entries_)
      if (k == key)
        {
          if (const auto *d = std::get_if<double>(&v))
            return *d;
          if (const auto *i = std::get_if<std::int64_t>(&v))
            return double(*i);
          throw std::out_of_range("summary key '" + key + "' is not a number");
        }
    throw std::out_of_range("summary has no key '" + key + "'");
  }

  namespace
  {
    struct Node
    {
      std::string name;
      const Summary::Value *value = nullptr;
      std::vector<Node> children;

      Node &child(const std::string &child_name)
      {
        for (Node &c : children)
          if (c.name == child_name)
            return c;
        children.push_back(Node{child_name, nullptr, {}});
        return children.back();
      }
    };

    void write_node(const Node &node, int depth, std::string &out)
    {
      if (node.value)
        {
          out += std::visit(ValueWriter{}, *node.value);
          return;
        }
      out += "{";
      for (std::size_t i = 0; i < node.children.size(); ++i)
        {
          out += (i ? ",\n" : "\n") + std::string(2 * (depth + 1), ' ') + json_string(node.children[i].name) + ": ";
          write_node(node.children[i], depth + 1, out);
        }
      out += "\n" + std::string(2 * depth, ' ') + "}";
    }
  } // namespace

  std::string Summary::to_json() const
  {
    Node root;
    for (const auto &[key, value] : entries_)
      {
        Node *node = &root;
        for (const auto &part : split_key(key))
          {
            if (node->value)
              throw std::logic_error("summary key '" + key + "' extends a key that holds a value");
            node = &node->child(part);
          }
        if (!node->children.empty())
          throw std::logic_error("summary key '" + key + "' is both a value and a group");
        node->value = &value;
      }
    std::string out;
    write_node(root, 0, out);
    return out + "\n";
  }

  void Summary::write(const std::string &path) const
  {
    const std::string tmp = path + ".partial";
    {
      std::ofstream f(tmp);
      if (!f)
        throw std::runtime_error("cannot write the summary '" + path + "'");
      f << to_json();
      if (!f)
        throw std::runtime_error("writing the summary '" + path + "' failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot move the summary into place at '" + path + "'");
  }
} // namespace kolsky::io
