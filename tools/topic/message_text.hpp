#pragma once
// A message as "field: value" lines (ros2 topic echo style), field names and order from the
// logger's visit_fields so every output format agrees on them.
#include <array>
#include <string>
#include <type_traits>
#include <vector>

#include "logger/csv_format.hpp"
#include "logger/message_fields.hpp"

namespace pf::topic {

namespace detail {

class YamlVisitor {
public:
    explicit YamlVisitor(std::string& out) : out_(out) {}

    template <class T>
    void operator()(const char* name, const T& value) {
        out_ += name;
        out_ += ": ";
        append(value);
        out_ += '\n';
    }

private:
    template <class T, std::size_t N>
    void append(const std::array<T, N>& values) {
        append_list(values);
    }
    template <class T>
    void append(const std::vector<T>& values) {
        append_list(values);
    }
    template <class List>
    void append_list(const List& values) {
        out_ += '[';
        bool first = true;
        for (const auto& v : values) {
            if (!first) out_ += ", ";
            first = false;
            append(static_cast<typename List::value_type>(v));
        }
        out_ += ']';
    }
    template <class T>
    void append(const T& value) {
        if constexpr (std::is_same_v<T, bool>) {
            out_ += value ? "true" : "false";
        } else if constexpr (std::is_floating_point_v<T>) {
            pf::logger::append_csv_double(out_, static_cast<double>(value));
        } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
            pf::logger::append_csv_unsigned(out_, value);
        } else if constexpr (std::is_integral_v<T>) {
            pf::logger::append_csv_signed(out_, value);
        } else if constexpr (pf::logger::detail::IsFixedString<T>::value) {
            out_ += '"';
            out_ += value.c_str();
            out_ += '"';
        } else {
            out_ += '"';
            out_ += std::string(value);
            out_ += '"';
        }
    }
    std::string& out_;
};

}  // namespace detail

template <class Message>
std::string message_text(const Message& message) {
    std::string out;
    detail::YamlVisitor visitor(out);
    pf::logger::visit_fields(message, visitor);
    return out;
}

}  // namespace pf::topic
