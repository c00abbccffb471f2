#pragma once
// The CSV dialect other tools parse (exact): one header line of field names in IDL order; a
// double[3] becomes <name>_x,_y,_z and a double[4] (always a quaternion) <name>_w,_x,_y,_z;
// sequences are one column with values joined by ';'; booleans 0/1; octets and integers in
// decimal; doubles with "%.17g" so they round-trip exactly; strings as is, quoted (RFC 4180)
// only when they contain a comma, a quote or a line break.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <fastrtps/utils/fixed_size_string.hpp>

#include "logger/message_fields.hpp"

namespace pf::logger {

// "pf/sim/truth" -> "pf_sim_truth.csv"
std::string csv_file_name(std::string_view topic);

void append_csv_double(std::string& out, double value);
void append_csv_unsigned(std::string& out, std::uint64_t value);
void append_csv_signed(std::string& out, std::int64_t value);
void append_csv_string(std::string& out, std::string_view text);

namespace detail {

template <class T>
struct IsFixedString : std::false_type {};
template <std::size_t N>
struct IsFixedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};

inline constexpr const char* kVectorAxes[] = {"x", "y", "z"};
inline constexpr const char* kQuaternionAxes[] = {"w", "x", "y", "z"};

class HeaderVisitor {
public:
    explicit HeaderVisitor(std::vector<std::string>& columns) : columns_(columns) {}

    template <class T>
    void operator()(const char* name, const T&) {
        columns_.emplace_back(name);
    }
    void operator()(const char* name, const std::array<double, 3>&) { expand(name, kVectorAxes); }
    void operator()(const char* name, const std::array<double, 4>&) { expand(name, kQuaternionAxes); }

private:
    template <std::size_t N>
    void expand(const char* name, const char* const (&axes)[N]) {
        for (const char* axis : axes) columns_.push_back(std::string(name) + "_" + axis);
    }
    std::vector<std::string>& columns_;
};

class RowVisitor {
public:
    explicit RowVisitor(std::string& out) : out_(out) {}

    template <class T>
    void operator()(const char*, const T& value) {
        separate();
        append_value(value);
    }
    template <std::size_t N>
    void operator()(const char*, const std::array<double, N>& values) {
        for (double v : values) {
            separate();
            append_csv_double(out_, v);
        }
    }
    template <class T>
    void operator()(const char*, const std::vector<T>& values) {
        separate();
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i > 0) out_ += ';';
            append_value(static_cast<T>(values[i]));
        }
    }

private:
    void separate() {
        if (!first_) out_ += ',';
        first_ = false;
    }
    template <class T>
    void append_value(const T& value) {
        if constexpr (std::is_same_v<T, bool>) {
            out_ += value ? '1' : '0';
        } else if constexpr (std::is_floating_point_v<T>) {
            append_csv_double(out_, static_cast<double>(value));
        } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
            append_csv_unsigned(out_, value);  // octets too: a number, never a raw byte
        } else if constexpr (std::is_integral_v<T>) {
            append_csv_signed(out_, value);
        } else if constexpr (IsFixedString<T>::value) {
            append_csv_string(out_, std::string_view(value.c_str(), value.size()));
        } else {
            append_csv_string(out_, std::string_view(value));
        }
    }
    std::string& out_;
    bool first_ = true;
};

}  // namespace detail

template <class Message>
std::vector<std::string> csv_columns() {
    std::vector<std::string> columns;
    detail::HeaderVisitor visitor(columns);
    visit_fields(Message{}, visitor);
    return columns;
}

// Appends one row without the line end.
template <class Message>
void append_csv_row(const Message& message, std::string& out) {
    detail::RowVisitor visitor(out);
    visit_fields(message, visitor);
}

}  // namespace pf::logger
