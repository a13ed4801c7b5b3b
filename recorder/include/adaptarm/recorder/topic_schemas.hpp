#pragma once
// The adaptarm topic types as MCAP schemas: the whole of idl/adaptarm.idl, embedded at build time,
// is the `omgidl` schema data of every type (it is self-contained, as the encoding requires).

#include <string>
#include <string_view>

namespace adaptarm::recorder {

inline constexpr char kSchemaEncoding[] = "omgidl";
/// Messages keep their 4-byte CDR encapsulation header.
inline constexpr char kMessageEncoding[] = "cdr";

/// The text of idl/adaptarm.idl as it was at build time.
std::string_view adaptarm_idl_text();

/// The MCAP schema name of a type of the IDL's adaptarm::msg module: "JointState" ->
/// "adaptarm::msg::JointState".
std::string schema_name_of(std::string_view type_name);

struct Schema;
/// A schema record's data as text: for an adaptarm recording, the IDL of the build that wrote it
/// (transport::cdr_fields_absent_from tells what its types lack).
std::string_view schema_text(const Schema& schema);

}  // namespace adaptarm::recorder
