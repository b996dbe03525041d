#pragma once
// Enum <-> name conversion from an enum's NLOHMANN_JSON_SERIALIZE_ENUM table, the one list of
// names each enum has (flags, params JSON and manifests all use it).
#include <string>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace bonnet {

/// The name of an enum value.
template <class E>
std::string enum_name(E value) {
  return nlohmann::json(value).template get<std::string>();
}

/// The enum value called `name`; throws InvalidInputError for a name not in the table.
/// (nlohmann maps an unknown name to the table's first entry without complaint, hence the
/// round trip.) `what` names the option in the message.
template <class E>
E parse_enum(const std::string& name, const std::string& what) {
  const E value = nlohmann::json(name).template get<E>();
  if (enum_name(value) != name) throw InvalidInputError(what + ": unknown value '" + name + "'");
  return value;
}

}  // namespace bonnet
