#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "wheelchair_hw/pose2d.h"

namespace slam_plugins {

// The path of one particle: its pose at every integration, as the newest
// node of a tree that all particles of a filter share. A node holds one pose
// and its parent (the pose before), so copying a path at resampling copies
// one pointer and extending it adds one node; the branches no particle holds
// any more are freed. Common history is stored once, however many particles
// descend from it.
//
// Copies may be used from different threads (the reference counts are
// atomic); one path object must not be written and read concurrently.
class ParticlePath {
 public:
  ParticlePath() = default;

  // Appends a pose (the next integration).
  void push(const wheelchair_hw::Pose2D& pose);

  bool empty() const { return !head_; }
  // Number of poses.
  std::size_t size() const { return head_ ? head_->depth + 1 : 0; }
  // The newest pose; the path must not be empty.
  const wheelchair_hw::Pose2D& back() const { return head_->pose; }

  // Every pose, oldest first.
  std::vector<wheelchair_hw::Pose2D> poses() const;

  // True when both paths end in the very same node.
  bool sameHead(const ParticlePath& other) const { return head_ == other.head_; }
  // Poses this path and `other` have in common (the depth of their last
  // common node + 1).
  std::size_t commonLength(const ParticlePath& other) const;

  // Distinct nodes held by a set of paths (shared history counted once);
  // walks the tree, O(nodes).
  static std::size_t countNodes(const std::vector<const ParticlePath*>& paths);
  static constexpr std::size_t kNodeBytes = 80;  // a node with its control block, roughly

 private:
  struct Node {
    wheelchair_hw::Pose2D pose;
    std::size_t depth = 0;  // poses before this one
    std::shared_ptr<Node> parent;
    Node(const wheelchair_hw::Pose2D& p, std::size_t d, std::shared_ptr<Node> up)
        : pose(p), depth(d), parent(std::move(up)) {}
    // Frees a long chain without recursing once per node.
    ~Node();
  };

  std::shared_ptr<Node> head_;
};

}  // namespace slam_plugins
