// Naming nodes in options and messages: by name, or by index when no node has that name (many real
// models have unnamed nodes); messages call a named node by its quoted name and an unnamed one `node 7`.
// Invariant: a plain decimal number is a name first: it means a node index only when no node has
// that exact name, so files whose nodes are named "0", "1", ... keep working as before.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libanim/core/result.h"
#include "libanim/gltf/document.h"

namespace anim {

// How a message names node `index`: 'Hip' (its name, quoted), or node 7 when it has no name.
std::string node_label(const Document& doc, int index);
// The same for a name already read (reports that keep names).
std::string node_label(int index, const std::string& name);

// The index a plain decimal number ("7", "007") names, or nullopt for anything else (signs, spaces,
// exponents, more than 9 digits). Range is not checked.
std::optional<int> parse_node_index(const std::string& text);

// Resolves an option naming one node (--effector, --joint, --target-node, a limits file's key): the
// first node with that name; else, when `text` is a plain decimal number below the node count, that
// node. kUsage, pointer /nodes: "OPTION: no node named 'X' (and X is not a node index: N nodes)".
Result<int> find_node(const Document& doc, const std::string& text, const std::string& option);

// Whether a joint pattern selects node `node`: the glob (* ? [abc], as in a shell) matches its name,
// or the pattern is a plain decimal number equal to `node` and no node has that name. Costs one glob
// match, plus a scan of the names only for the node the number names.
bool node_matches(const Document& doc, int node, const std::string& pattern);

// Every node the pattern selects, ascending (node_matches over all nodes).
std::vector<int> match_nodes(const Document& doc, const std::string& pattern);

// The message for a pattern that selects no node: "no joint matches 'X' (and X is not a node index:
// N nodes)", or another `noun` than joint; callers prefix the option.
std::string no_node_matches(const Document& doc, const std::string& pattern, const std::string& noun = "joint");

}  // namespace anim
