#include "dds/topic_types.hpp"

namespace pf::dds {

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_generated_type(const std::string& type_name) {
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> found;
    for (const char* topic : kAllTopics) {
        visit_topic_type(topic, [&](auto tag) {
            using PubSubType = typename decltype(tag)::type;
            auto candidate = std::make_unique<PubSubType>();
            if (!found && type_name == candidate->getName()) found = std::move(candidate);
        });
    }
    return found;
}

std::string known_topics_list() {
    std::string out;
    for (const char* topic : kAllTopics) {
        if (!out.empty()) out += ", ";
        out += topic;
    }
    return out;
}

}  // namespace pf::dds
