#pragma once
// What every bench subcommand does with its record: the JSON on stdout and,
// with --out, in a file written whole or not at all.

#include <exception>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "fallrecon/error.hpp"
#include "io/atomic_file.hpp"

namespace fallrecon::app {

inline void emit_bench_json(const nlohmann::json& record, const std::string& out_path) {
    const std::string text = record.dump(2) + "\n";
    std::cout << text;
    if (out_path.empty()) return;
    try {
        write_file_atomically(out_path, text);
    } catch (const std::exception&) {
        throw InputError(out_path, "", "a writable output file (its folder must exist)");
    }
}

}  // namespace fallrecon::app
