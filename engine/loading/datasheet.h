#pragma once
/// A block type's datasheet (`blocksim blocks TYPE`) with its port table generated from the
/// ports an instance really declares, so the table cannot drift from the code.
///
/// The instance is built from the documented defaults and the `example` of every required
/// parameter (the same instance the datasheet self-test builds). For each declared port the
/// row takes the name, direction, size ("inherited" or the declared shape) and unit from the
/// declaration; the description comes from the declaration, or else from the BlockDoc row of
/// the same name. BlockDoc rows that match no declared port are the optional ports the
/// example instance does not have (e.g. an Integrator's 'reset'): they are kept as written.

#include <memory>
#include <string>
#include <vector>

#include "engine/model/registry.h"

namespace engine {

/// True for a size written as a plain number or RxC ("3", "2x3"), not a parameter ("n").
bool plain_size(const std::string& size);
/// True when `port` belongs to a documented numbered family "in1..inN" (in1, in2, ... and
/// the single-port form "in").
bool in_port_family(const std::string& family, const std::string& port);
/// A port's unit as the datasheet prints it: "-" for dimensionless or unstated.
std::string port_unit(const std::string& unit);

/// A block of `type` built from its documented defaults and examples.
std::unique_ptr<Block> example_block(const Registry& reg, const std::string& type);

/// Port rows of `doc` generated from `block`'s declarations (see the file comment).
std::vector<PortDoc> declared_port_rows(const BlockDoc& doc, const Block& block);

/// The block table of docs/blocks.md: per category (alphabetical), one Markdown table row per
/// type with its summary, reference and the file its declaration lives in ('|' escaped).
std::string block_table_markdown(const Registry& reg);

/// The datasheet of `type` with generated port rows (format_doc's layout).
std::string format_datasheet(const Registry& reg, const std::string& type);

}  // namespace engine
